#include "read_pixels.h"

#include <cstring>

#include "gl_api.h"

namespace shearlab {

RgbaImage readPixels(int x, int y, int width, int height) {
  RgbaImage image(width, height);
  if (width <= 0 || height <= 0) return image;
  glFinish();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<uint8_t> bottomUp(image.pixels.size());
  glReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
  const size_t row = size_t(width) * 4;
  for (int r = 0; r < height; ++r)
    std::memcpy(&image.pixels[size_t(r) * row], &bottomUp[size_t(height - 1 - r) * row], row);
  return image;
}

}  // namespace shearlab
