// Presets by name: `shearlab run demo` finds demo.json in ./presets, then in the installed
// share folder (<exe dir>/../share/shearlab/presets), then in the source tree's presets/.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace shearlab {

// A preset name that none of the folders holds; the message lists the folders searched and
// the presets found there.
struct PresetNotFound : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The folders searched for a preset name, in order (whether they exist or not): ./presets,
// the installed presets beside the running executable, the source tree's presets/.
std::vector<std::string> presetSearchPath();
// The first of them that exists (the window's scenes panel lists it); "presets" if none does.
std::string defaultPresetDir();
// `preset` as a file to load: a path (it holds a '/', ends in .json, or is an existing file)
// is returned as it is; a bare name NAME is the first NAME.json of presetSearchPath().
// Throws PresetNotFound for a name no folder holds.
std::string resolvePreset(const std::string& preset);

}  // namespace shearlab
