// Numerical guards: a run that goes bad stops with a diagnosis (what, which disk or contact,
// which step and strain) instead of writing nonsense. checkStep is cheap (every step, from
// the step's sums, which any NaN reaches); checkState scans everything (at each sample).
#pragma once
#include <optional>
#include <string>

namespace shearlab {

class Simulation;

std::optional<std::string> checkStep(const Simulation& sim);
std::optional<std::string> checkState(const Simulation& sim);

}  // namespace shearlab
