// The message a preset's JSON text is refused with, for tests of the schema's checks.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/io/preset.h"

namespace shearlab {

// "" when the text is a valid scene.
inline std::string presetErrorOf(const std::string& text) {
  try {
    sceneFromJson(nlohmann::json::parse(text), "test.json");
  } catch (const PresetError& e) {
    return e.what();
  }
  return "";
}

}  // namespace shearlab
