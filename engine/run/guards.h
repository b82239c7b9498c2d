// Numerical guards: a run that goes bad stops with a diagnosis (what, which disk or contact,
// which step and strain) instead of writing nonsense. checkStep is cheap (every step, from
// the step's sums, which any NaN reaches); checkState scans everything (at each sample) and,
// every few thousand steps, checks that the explicit step is linearly stable.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace shearlab {

class Simulation;

std::optional<std::string> checkStep(const Simulation& sim);
std::optional<std::string> checkState(const Simulation& sim);

// Linear stability of the explicit overdamped step. Beyond dt lambda_max = 2 (lambda_max: the
// stiffest mode of the drag-weighted stiffness of the contact network and the top wall; in
// the inertial step the masses join the drags and the dashpots the stiffness) the
// contacts chatter: bounded by contacts opening, so no NaN and no overlap guard catches it,
// but every observable is wrong. Estimated by power iteration over the current contacts.
struct StabilityEstimate {
  double dtLambda = 0;   // dt * lambda_max; the step is unstable above 2
  double wallShare = 0;  // weight of the top wall in the stiffest mode (0..1)
};
StabilityEstimate explicitStability(const Simulation& sim, int iterations = 30);
// The diagnosis if dt lambda_max > 2 (shear only). checkState calls it at the first
// kStabilityFirstSamples samples and then every kStabilityCheckSteps steps.
std::optional<std::string> checkStability(const Simulation& sim);
inline constexpr int64_t kStabilityCheckSteps = 4096;
inline constexpr size_t kStabilityFirstSamples = 5;

}  // namespace shearlab
