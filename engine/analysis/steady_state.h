// Steady-state means with error bars. The start-up transient is detected, not assumed: the
// steady window starts at the first strain t0 where the block means of H and mu over
// [t0, t0 + b) and [t0 + b, t0 + 2b) agree within 2 sigma (b = transient_block). Error bars are
// the standard error of block means over blocks of at least error_block strain.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "../observables.h"

namespace shearlab {

struct Estimate {
  double mean = 0;
  double error = 0;  // NaN when fewer than two blocks
};

struct SteadyState {
  bool reached = false;    // false: the fallback window (second half) was used
  double startStrain = 0;  // start of the steady window
  double endStrain = 0;
  size_t samples = 0;
  size_t blocks = 0;
  double blockStrain = 0;
  std::map<std::string, Estimate> values;  // every numeric Sample field
  double energyResidual = 0;               // |<P_ext> - <D_visc> - <D_slid> - <D_roll>| / <P_ext>
  // Linear trend per unit strain of the block means of H, phi and mu over the window, with its
  // standard error: a slow drift that the block test cannot see shows up here.
  std::map<std::string, Estimate> drift;
  std::vector<std::string> driftWarnings;  // trends beyond 3 standard errors
};

SteadyState analyseSteadyState(const std::vector<Sample>& samples, double transientBlock,
                               double errorBlock);

// Means and block errors over the samples after `fromStrain` (reached is left false).
SteadyState estimateWindow(const std::vector<Sample>& samples, double fromStrain,
                           double errorBlock);

// Start of the steady window (strain), or a negative value if no two blocks ever agree.
double detectTransientEnd(const std::vector<Sample>& samples, double block);

}  // namespace shearlab
