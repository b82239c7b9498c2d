// An 8-bit sRGB colour with alpha, the unit every colour mode and legend speaks.
#pragma once
#include <cstdint>

namespace shearlab {

struct Rgba {
  uint8_t r = 0, g = 0, b = 0, a = 255;
  static constexpr Rgba hex(uint32_t rgb, uint8_t alpha = 255) {
    return {static_cast<uint8_t>(rgb >> 16), static_cast<uint8_t>(rgb >> 8),
            static_cast<uint8_t>(rgb), alpha};
  }
  // Packed as the bytes r, g, b, a in memory (what GL reads as GL_UNSIGNED_BYTE x4).
  uint32_t packed() const {
    return uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24;
  }
  friend bool operator==(Rgba p, Rgba q) {
    return p.r == q.r && p.g == q.g && p.b == q.b && p.a == q.a;
  }
};

}  // namespace shearlab
