#include "frame_files.h"

#include <cstdio>
#include <filesystem>

namespace shearlab {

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
