#include "preset_lookup.h"

#include <filesystem>
#include <set>
#include <system_error>

#ifndef SHEARLAB_INSTALLED_PRESETS
#define SHEARLAB_INSTALLED_PRESETS "../share/shearlab/presets"  // from the executable's folder
#endif
#ifndef SHEARLAB_SOURCE_PRESETS
#define SHEARLAB_SOURCE_PRESETS ""
#endif

namespace shearlab {
namespace {

namespace fs = std::filesystem;

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::vector<std::string> presetSearchPath() {
  std::vector<std::string> dirs = {"presets"};
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    dirs.push_back((self.parent_path() / SHEARLAB_INSTALLED_PRESETS).lexically_normal().string());
  if (*SHEARLAB_SOURCE_PRESETS) dirs.push_back(SHEARLAB_SOURCE_PRESETS);
  return dirs;
}

std::string defaultPresetDir() {
  std::error_code ec;
  for (const std::string& dir : presetSearchPath())
    if (fs::is_directory(dir, ec)) return dir;
  return "presets";
}

std::string resolvePreset(const std::string& preset) {
  std::error_code ec;
  if (preset.empty() || preset.find('/') != std::string::npos || endsWith(preset, ".json") ||
      fs::is_regular_file(preset, ec))
    return preset;
  const std::vector<std::string> dirs = presetSearchPath();
  std::set<std::string> names;
  for (const std::string& dir : dirs) {
    const fs::path file = fs::path(dir) / (preset + ".json");
    if (fs::is_regular_file(file, ec)) return file.string();
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".json") names.insert(entry.path().stem().string());
  }
  std::string message =
      "no preset named '" + preset + "' (a file or a name): looked for " + preset + ".json in";
  for (size_t k = 0; k < dirs.size(); ++k)
    message += (k ? ", " : " ") + dirs[k] + (fs::is_directory(dirs[k], ec) ? "" : " (missing)");
  if (names.empty()) {
    message += "; none holds a preset";
  } else {
    message += "; presets found:";
    for (const std::string& n : names) message += " " + n;
  }
  throw PresetNotFound(message);
}

}  // namespace shearlab
