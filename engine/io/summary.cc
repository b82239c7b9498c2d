#include "summary.h"

#include <cmath>

#include "../version.h"
#include "preset.h"

namespace shearlab {

using nlohmann::json;

namespace {
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
}  // namespace

json summaryJson(const Scene& scene, const SteadyState& steady, const RunCost& cost,
                 const std::vector<std::string>& warnings) {
  json j = json::object();
  j["scene"] = scene.name;
  j["scene_hash"] = sceneHash(scene);
  j["version"] = kVersion;
  j["parameters"] = sceneToJson(scene);
  j["steady_state"] = {
      {"reached", steady.reached},
      {"start_strain", steady.startStrain},
      {"end_strain", steady.endStrain},
      {"samples", steady.samples},
      {"blocks", steady.blocks},
      {"block_strain", steady.blockStrain},
      {"note", steady.reached ? "window starts where successive transient blocks agree "
                                "within 2 sigma"
                              : "no two transient blocks agreed: the second half of the "
                                "run was used; run longer"}};
  for (const auto& [name, e] : steady.values) {
    if (name == "step" || name == "time" || name == "strain") continue;
    j[name] = {{"mean", number(e.mean)}, {"error", number(e.error)}};
  }
  j["energy_residual"] = number(steady.energyResidual);
  json drift = json::object();
  for (const auto& [name, e] : steady.drift)
    drift[name] = {{"per_strain", number(e.perStrain)}, {"error", number(e.error)}};
  j["steady_state"]["drift"] = drift;
  j["particle_steps_per_s"] = cost.particleStepsPerSecond();
  j["cost"] = {{"wall_seconds", cost.wallSeconds},
               {"preparation_steps", cost.prepSteps},
               {"shear_steps", cost.shearSteps},
               {"particles", cost.particles},
               {"particle_steps", cost.particleSteps()},
               {"particle_steps_per_s", cost.particleStepsPerSecond()},
               {"threads", cost.threads}};
  j["warnings"] = warnings;
  return j;
}

}  // namespace shearlab
