// A frame in memory: RGBA 8-bit, rows top to bottom (as PNG stores them).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rgba.h"

namespace shearlab {

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // width * height * 4 bytes, top row first

  RgbaImage() = default;
  RgbaImage(int w, int h) : width(w), height(h), pixels(size_t(w) * h * 4, 0) {}
  Rgba at(int x, int y) const {
    const uint8_t* p = &pixels[(size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  void set(int x, int y, Rgba c) {
    uint8_t* p = &pixels[(size_t(y) * width + x) * 4];
    p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
  }
};

}  // namespace shearlab
