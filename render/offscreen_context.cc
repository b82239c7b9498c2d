#include "offscreen_context.h"

#include <GL/osmesa.h>
#include "gl_api.h"

namespace shearlab {

OffscreenContext::OffscreenContext(int width, int height) : width_(width), height_(height) {
  GLint maxWidth = 0, maxHeight = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &maxWidth);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &maxHeight);
  if (width < 1 || height < 1 || (maxWidth > 0 && width > maxWidth) ||
      (maxHeight > 0 && height > maxHeight))
    throw OffscreenError("off-screen frame size " + std::to_string(width) + "x" +
                         std::to_string(height) + " is outside what OSMesa supports (1x1 to " +
                         std::to_string(maxWidth) + "x" + std::to_string(maxHeight) + ")");
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_)
    throw OffscreenError(
        "OSMesa could not create an OpenGL 3.3 compatibility-profile context (is libOSMesa "
        "from Mesa >= 12 with the llvmpipe driver installed?)");
  buffer_.assign(size_t(width) * height * 4, 0);
  makeCurrent();
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  description_ = std::string("OSMesa, OpenGL ") + (version ? version : "?") + ", " +
                 (renderer ? renderer : "?");
}

OffscreenContext::~OffscreenContext() {
  if (context_) OSMesaDestroyContext(context_);
}

void OffscreenContext::makeCurrent() {
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw OffscreenError("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                         std::to_string(height_) + " buffer");
}

}  // namespace shearlab
