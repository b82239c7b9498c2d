// The parts of headless.h that need no GL: sizes and settings.
#include <cstdio>
#include <filesystem>
#include <string>

#include "headless.h"

namespace shearlab {

bool parseFrameSize(const std::string& text, int& width, int& height) {
  int w = 0, h = 0, used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &w, &h, &used) != 2 || size_t(used) != text.size())
    return false;
  if (w < kMinFrameSide || h < kMinFrameSide || w > kMaxFrameSide || h > kMaxFrameSide)
    return false;
  width = w, height = h;
  return true;
}

}  // namespace shearlab
