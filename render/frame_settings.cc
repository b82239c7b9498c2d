// The parts of headless.h that need no GL: sizes and frame file names.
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

std::string framePath(const std::string& framesDir, int64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(index));
  return (std::filesystem::path(framesDir) / name).string();
}

int64_t nextFrameIndex(const std::string& framesDir) {
  std::error_code ec;
  int64_t next = 0;
  for (const auto& entry : std::filesystem::directory_iterator(framesDir, ec)) {
    const std::string name = entry.path().filename().string();
    long long index = -1;
    int used = 0;
    if (std::sscanf(name.c_str(), "frame_%lld.png%n", &index, &used) == 1 &&
        size_t(used) == name.size() && index >= next)
      next = index + 1;
  }
  return next;
}

}  // namespace shearlab
