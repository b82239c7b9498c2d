// summary.json: steady-state means with error bars under the observable names of the log,
// each as {"mean": ..., "error": ...}, the energy-balance residual and the run's cost.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../scene.h"
#include "../analysis/steady_state.h"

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

nlohmann::json summaryJson(const Scene& scene, const SteadyState& steady, const RunCost& cost,
                           const std::vector<std::string>& warnings);

}  // namespace shearlab
