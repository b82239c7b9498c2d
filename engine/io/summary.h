// summary.json: steady-state means with error bars under the observable names of the log (plus
// mu_bottom), each as {"mean": ..., "error": ...}, the steady-state verdict, the energy-balance
// residual and the run's cost.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/analysis/steady_state.h"
#include "engine/scene/scene.h"

namespace shearlab {

struct RunCost {
  double wallSeconds = 0;
  int64_t prepSteps = 0, shearSteps = 0;
  double particles = 0;  // grains stepped (free + wall)
  int threads = 1;
  double particleSteps() const { return particles * static_cast<double>(prepSteps + shearSteps); }
  double particleStepsPerSecond() const {
    return wallSeconds > 0 ? particleSteps() / wallSeconds : 0;
  }
};

// The "steady_state" object: the window, the verdict with its reasons, drifts, force balance,
// the estimate of further strain and a note stating the criterion.
nlohmann::json steadyStateJson(const SteadyState& steady);

nlohmann::json summaryJson(const Scene& scene, const SteadyState& steady, const RunCost& cost,
                           const std::vector<std::string>& warnings);

}  // namespace shearlab
