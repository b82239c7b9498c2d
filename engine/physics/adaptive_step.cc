#include "engine/physics/adaptive_step.h"

#include <algorithm>
#include <cmath>

namespace shearlab {

double nextSubstep(double remaining, const SubstepBounds& bounds) {
  const double longest = bounds.longest();
  if (!(longest < remaining)) return remaining;
  const double parts = std::ceil(remaining / longest);
  return remaining / parts;
}

}  // namespace shearlab
