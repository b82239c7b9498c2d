// Steady state as a state point. A window [t0, end] of the run is steady only if all hold:
//  (a) the start-up block test has passed at or before t0: the block means of H and mu over
//      [t, t + b) and [t + b, t + 2b) agree within 2 sigma (b = transient_block) for some t <= t0
//      after the pre-shear;
//  (b) H, phi, mu and p_bottom show no significant linear drift over the window: a drift is
//      flagged when |slope| > 2 sigma_slope AND |slope * window| > 2 x (error of the window mean)
//      -- statistically real and large against the precision the window claims;
//  (c) force balance: the window means of p_bottom - p and sigma_bottom - sigma are zero within
//      2 standard errors of the difference, or within 1% of <p> (a floor, so that a very long
//      window is not refused for a 0.1% systematic);
//  (d) the window holds at least minBlocks blocks of error_block strain;
//  (e) no pre-shear sample is in it (t0 >= the strain of the last pre-shear sample).
// Candidate starts t0 are scanned on a grid of transient_block / 2 from the end of the pre-shear;
// the earliest t0 that satisfies all wins. Otherwise the second half after the pre-shear is
// reported with reached = false, every failed condition in plain words and an estimate of how
// many more strains would be needed.
//
// Error bars are standard errors of block means over blocks of at least error_block strain.
// Ratios (mu, mu_bottom, J, Dt_*, cont_visc_ratio) are ratios of block-averaged means, because
// the mean of per-sample ratios is biased when the denominator p fluctuates; their errors come
// from the scatter of the per-block ratios.
#pragma once
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "engine/physics/observables.h"

namespace shearlab {

struct Estimate {
  double mean = 0;
  double error = 0;  // NaN when fewer than two blocks
};

struct SteadyCriteria {
  double transientBlock = 2.0;  // strain per block of the start-up block test (a)
  double errorBlock = 1.0;      // strain per block for error bars, drifts and force balance
  int minBlocks = 4;            // (d)
  double sigmas = 2.0;          // thresholds of (a), (b) and (c) in standard errors
  double balanceFloor = 0.01;   // (c): tolerance floor as a fraction of <p>
};

// Linear trend of a quantity's block means over the window.
struct Drift {
  double perStrain = NAN, error = NAN;  // slope and its standard error
  double change = NAN;                  // perStrain * window length
  double meanError = NAN;               // error bar of the window mean
  bool significant = false;
};

// One wall quantity (pressure or shear stress) on both walls; difference = bottom - top, its
// error the standard error of the block means of the per-sample difference.
struct WallBalance {
  Estimate top, bottom, difference;
  double tolerance = NAN;  // max(sigmas * difference.error, balanceFloor * <p>)
  bool evaluated = false;  // needs two blocks
  bool balanced = true;
};

struct SteadyState {
  SteadyCriteria criteria;  // what the window was judged by
  bool reached = false;     // false: the fallback window (second half after pre-shear) was used
  double startStrain = 0;   // the window is (startStrain, endStrain]
  double endStrain = 0;
  size_t samples = 0;
  size_t blocks = 0;
  double blockStrain = 0;
  double preshearEnd = 0;    // strain of the last pre-shear sample, 0 without pre-shear
  double transientEnd = -1;  // first start where the block test (a) passes; -1: never
  std::map<std::string, Estimate> values;  // every numeric Sample field, plus mu_bottom
  double energyResidual = 0;               // |<P_ext> - <D_visc> - <D_slid> - <D_roll>| / <P_ext>
  std::map<std::string, Drift> drift;      // H, phi, mu, p_bottom (when three blocks or more)
  WallBalance pressure, shear;
  std::vector<std::string> reasons;  // why the window is not a state point; empty when reached
  // Not reached: further strain the run needs (NaN when reached), and what it is based on.
  double moreStrain = NAN;
  std::string moreStrainQuantity;
  std::string moreStrainMethod;
};

// Cheap enough to call during a run (well under 10 ms for 5,000 samples).
SteadyState analyseSteadyState(const std::vector<Sample>& samples, const SteadyCriteria& criteria);
SteadyState analyseSteadyState(const std::vector<Sample>& samples, double transientBlock,
                               double errorBlock);

// The window after `fromStrain` judged by (b)-(d), with its means and block errors; reached is
// left false and the block test (a) is not applied.
SteadyState estimateWindow(const std::vector<Sample>& samples, double fromStrain,
                           const SteadyCriteria& criteria);
SteadyState estimateWindow(const std::vector<Sample>& samples, double fromStrain,
                           double errorBlock);

// Start of the first pair of agreeing transient blocks at or after `fromStrain` (scanned in steps
// of block / 2 from there), or a negative value if no two blocks ever agree.
double detectTransientEnd(const std::vector<Sample>& samples, double block, double fromStrain = 0);

// Strain of the last sample taken during the pre-shear; 0 if there is none.
double preshearEnd(const std::vector<Sample>& samples);

// Time to steady: the strain of the first sample at which the run, cut there (cuts every
// error block), has a window that passes the criterion; infinity if none does.
double strainWhenFirstSteady(const std::vector<Sample>& samples, const SteadyCriteria& criteria);

// The lines the CLI prints: whether a state point was reached and from which strain, what
// drifts, the force balance and the estimate of further strain.
std::vector<std::string> steadyStateReport(const SteadyState& steady);

}  // namespace shearlab
