// Adaptive shear step (scene field adaptive_dt, LF-DEM's approach): each step of the scene's dt
// is filled with equal substeps, each no longer than two bounds, re-evaluated before every
// substep:
//  - displacement: the fastest free disk's non-affine displacement in one substep (predicted
//    from the last substep's speed) stays below adaptive_displacement overlap scales Delta D;
//  - stability (the explicit overdamped and inertial steps): dt lambda_max <=
//    adaptive_stability, lambda_max of the drag-weighted contact stiffness from a power
//    iteration warm-started from the last step's mode (physics/stiffest_mode.h), a few
//    iterations once per step of the scene. It approaches lambda_max from below, so the
//    explicit limit (2) keeps a margin of 2 at the default adaptive_stability of 1; the guards
//    check it independently. The inertial step's drags gain 2 m / dt (its limit is
//    dt^2 K < 4 m + 2 c_d dt), taken at the scene's whole dt.
// Observables stay per step of the scene's dt: substeps enter its sums weighted by their length
// (the inertial kinetic energy change, an energy, by their sum).
#pragma once
#include <limits>

namespace shearlab {

struct SubstepBounds {
  double stability = std::numeric_limits<double>::infinity();     // longest stable substep
  double displacement = std::numeric_limits<double>::infinity();  // longest resolved substep
  double longest() const {  // NaN when either is (then no bound applies)
    return stability != stability || displacement != displacement
               ? stability + displacement
               : (stability < displacement ? stability : displacement);
  }
};

// The next substep: `remaining` split into the fewest equal parts no longer than
// bounds.longest(), but into no more than `maxParts`; the whole of it when it fits (then
// exactly `remaining`). A NaN bound is no bound; a zero one asks for maxParts parts.
double nextSubstep(double remaining, const SubstepBounds& bounds, double maxParts);

// The dt lambda_max a substep of the inertial step may have with its normal dashpots of
// damping ratio zeta. They act with the last velocities (explicitly), so a mode is stable only
// below h^2 K + 2 c_n h < 4 m + 2 c_d h, while lambda_max counts K against the drags and masses
// alone. With s = h lambda_max, 2 c_n h / (2 m + c_d h) <= 2 sqrt 2 zeta sqrt(s) in every regime
// (the heavy disks' is the worst), so s + 2 sqrt 2 zeta sqrt(s) <= stability keeps the
// undamped margin: s = (sqrt(2 zeta^2 + stability) - sqrt 2 zeta)^2. zeta = 0 gives stability.
double dampedStability(double stability, double zeta);

// Substeps one step may take: a bound that collapses (a speed that overflows in a run going
// bad) cannot hang the step; the last substep takes what remains and the guards judge it.
inline constexpr int kMaxSubstepsPerStep = 100000;

}  // namespace shearlab
