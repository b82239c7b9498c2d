// An OpenGL context with no display: OSMesa (Mesa's software rasteriser, llvmpipe) drawing into
// a buffer in memory. Requested as 3.3+ compatibility profile (Mesa gives 4.5): the disk and
// segment shaders need 3.3, ImGui's OpenGL2 backend needs the compatibility profile.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gl_context.h"

struct osmesa_context;  // OSMesaContext, without pulling GL/osmesa.h into every includer

namespace shearlab {

struct OffscreenError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OffscreenContext : public GlContext {
 public:
  // Creates the context and makes it current on the calling thread; throws OffscreenError.
  OffscreenContext(int width, int height);
  ~OffscreenContext() override;
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void makeCurrent() override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string description() const override { return description_; }

 private:
  osmesa_context* context_ = nullptr;
  int width_, height_;
  std::vector<uint8_t> buffer_;
  std::string description_;
};

}  // namespace shearlab
