// Where GL draws: an off-screen buffer (OffscreenContext) or, later, a GLFW window. The
// renderer only needs a current context; it never creates one.
#pragma once
#include <string>

namespace shearlab {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Binds the context to the calling thread (a context is current on one thread at a time).
  virtual void makeCurrent() = 0;
  // Size of the default framebuffer in pixels.
  virtual int width() const = 0;
  virtual int height() const = 0;
  // Shows the frame (swap buffers for a window; nothing off-screen).
  virtual void present() {}
  // GL version and renderer, for messages and benchmark reports.
  virtual std::string description() const = 0;
};

}  // namespace shearlab
