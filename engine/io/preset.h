// Presets: JSON scene files validated field by field against the schema (scene_schema.h).
// Every problem is reported with the file, the field and what is allowed, before any work.
#pragma once
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

struct PresetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads, parses and validates a preset file. The scene is named after the file's stem.
Scene loadPreset(const std::string& path);
// Validates the fields of `j` on top of `base`; `origin` prefixes messages (a file name).
Scene sceneFromJson(const nlohmann::json& j, const std::string& origin, Scene base = Scene{});
// Applies "key=value" (value as JSON; a bare word is taken as a string) with the same checks.
void applyOverride(Scene& scene, const std::string& assignment);
// Several at once, checked together: fields that only make sense together (integrator and
// density) can be set in any order. A later assignment of the same field wins.
void applyOverrides(Scene& scene, const std::vector<std::string>& assignments);

// Every field, resolved, in schema order (plus "name").
nlohmann::json sceneToJson(const Scene& scene);
// A scene written out in full (a checkpoint's, a log header's, a preset the window saved) by an
// older shearlab holds a field's former default where the run left it unset. Read it as
// written; if that is refused, or its hash is not `expectedHash` (when given), read it again
// with the former defaults dropped, so that they take today's, as fields added since do.
Scene recordedSceneFromJson(nlohmann::json j, const std::string& origin, Scene base,
                            const std::string& expectedHash = "");
// Hash of the fields that change results: two runs with the same hash compute the same thing.
std::string sceneHash(const Scene& scene);

}  // namespace shearlab
