// Per-sample observables of the inertial mode (null in overdamped runs): the inertial number
// I = gamma_dot D sqrt(rho / p) and St = I^2 / J with the sample's measured p (D = 1, the mean
// diameter), the kinetic energy, the collisional dissipation, and the energy balance
//   P_ext = D_visc + D_cont + D_coll + dE_kin/dt   (energy_residual from it).
#pragma once
#include "engine/physics/observables.h"

namespace shearlab {

// Kinetic energy of the free disks at the stored velocities: translation, plus rotation when
// disks have torques (friction), in the lab frame (total) and relative to the affine flow
// V^a, omega^a (non-affine).
struct KineticEnergy {
  double total = 0, nonAffine = 0;
};
KineticEnergy kineticEnergy(const State& s, double density, bool friction, double gammaDot,
                            double yOrigin, double dt);

// Fills the inertial fields of `out` (measured by measureSample) and replaces its
// energy_residual by the inertial balance's.
void measureInertial(const SampleInputs& in, const IntervalSums& interval, Sample& out);

}  // namespace shearlab
