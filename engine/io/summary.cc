#include "summary.h"

#include <cmath>
#include <sstream>

#include "engine/version.h"
#include "preset.h"

namespace shearlab {

using nlohmann::json;

namespace {
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

// The criterion in words, with the numbers the window was judged by.
std::string steadyNote(const SteadyCriteria& c) {
  std::ostringstream m;
  m.precision(3);
  m << "a window after the pre-shear is a state point only if: successive " << c.transientBlock
    << "-strain blocks of H and mu agree within " << c.sigmas << " sigma at or before its start; "
    << "H, phi, mu and p_bottom show no significant linear drift over it (a drift is flagged "
       "when |slope| > "
    << c.sigmas << " sigma_slope and |slope x window length| > " << c.sigmas
    << " x the error of the window mean); both walls carry the same pressure and shear stress "
       "(bottom - top zero within "
    << c.sigmas << " standard errors of the difference, or within " << 100 * c.balanceFloor
    << "% of <p>); and it holds at least " << c.minBlocks << " blocks of " << c.errorBlock
    << " strain. The earliest start on a grid of " << 0.5 * c.transientBlock
    << " strain after the pre-shear wins; if none passes, the second half after the pre-shear "
       "is reported as not steady. mu, mu_bottom, J, Dt_* and cont_visc_ratio are ratios of "
       "block-averaged means (the mean of per-sample ratios is biased when p fluctuates); "
       "errors are standard errors over the blocks.";
  return m.str();
}

json wallJson(const WallBalance& w) {
  return {{"top", number(w.top.mean)},
          {"bottom", number(w.bottom.mean)},
          {"difference", number(w.difference.mean)},
          {"error", number(w.difference.error)},
          {"tolerance", number(w.tolerance)},
          {"balanced", w.evaluated ? json(w.balanced) : json(nullptr)}};
}
}  // namespace

json steadyStateJson(const SteadyState& steady) {
  json drift = json::object();
  for (const auto& [name, d] : steady.drift)
    drift[name] = {{"per_strain", number(d.perStrain)},
                   {"error", number(d.error)},
                   {"change_over_window", number(d.change)},
                   {"window_mean_error", number(d.meanError)},
                   {"significant", d.significant}};
  const json p = wallJson(steady.pressure), sigma = wallJson(steady.shear);
  json balance = {{"p_top", p["top"]},
                  {"p_bottom", p["bottom"]},
                  {"difference", p["difference"]},
                  {"error", p["error"]},
                  {"tolerance", p["tolerance"]},
                  {"sigma_top", sigma["top"]},
                  {"sigma_bottom", sigma["bottom"]},
                  {"sigma_difference", sigma["difference"]},
                  {"sigma_error", sigma["error"]},
                  {"sigma_tolerance", sigma["tolerance"]},
                  {"pressure_balanced", p["balanced"]},
                  {"shear_balanced", sigma["balanced"]}};
  const bool more = !steady.reached && std::isfinite(steady.moreStrain);
  return {{"reached", steady.reached},
          {"start_strain", steady.startStrain},
          {"end_strain", steady.endStrain},
          {"preshear_end_strain", steady.preshearEnd},
          {"transient_end_strain",
           steady.transientEnd >= 0 ? json(steady.transientEnd) : json(nullptr)},
          {"samples", steady.samples},
          {"blocks", steady.blocks},
          {"block_strain", steady.blockStrain},
          {"reasons", steady.reasons},
          {"more_strain_estimate", more ? json(steady.moreStrain) : json(nullptr)},
          {"more_strain_quantity", more ? json(steady.moreStrainQuantity) : json(nullptr)},
          {"more_strain_method", more ? json(steady.moreStrainMethod) : json(nullptr)},
          {"drift", drift},
          {"force_balance", balance},
          {"note", steadyNote(steady.criteria)}};
}

json summaryJson(const Scene& scene, const SteadyState& steady, const RunCost& cost,
                 const std::vector<std::string>& warnings) {
  json j = json::object();
  j["scene"] = scene.name;
  j["scene_hash"] = sceneHash(scene);
  j["version"] = kVersion;
  j["parameters"] = sceneToJson(scene);
  j["steady_state"] = steadyStateJson(steady);
  for (const auto& [name, e] : steady.values) {
    if (name == "step" || name == "time" || name == "strain" || name == "preshear") continue;
    j[name] = {{"mean", number(e.mean)}, {"error", number(e.error)}};
  }
  j["energy_residual"] = number(steady.energyResidual);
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
