// Reads the current framebuffer back into memory, rows flipped to top-first.
#pragma once
#include "image.h"

namespace shearlab {

// The rectangle (x, y, width, height) in GL window coordinates (origin bottom-left).
RgbaImage readPixels(int x, int y, int width, int height);

}  // namespace shearlab
