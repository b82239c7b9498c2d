#include "engine/physics/adaptive_step.h"

#include <algorithm>
#include <cmath>

namespace shearlab {

double nextSubstep(double remaining, const SubstepBounds& bounds, double maxParts) {
  const double longest = bounds.longest();
  if (!(longest < remaining) || !(maxParts > 1)) return remaining;  // fits, NaN, or no budget
  const double parts = longest > 0 ? std::min(std::ceil(remaining / longest), maxParts) : maxParts;
  return remaining / parts;
}

double dampedStability(double stability, double zeta) {
  const double root = std::sqrt(2 * zeta * zeta + stability) - std::sqrt(2.0) * zeta;
  return root * root;
}

}  // namespace shearlab
