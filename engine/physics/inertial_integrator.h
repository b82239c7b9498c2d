// The inertial step (integrator "inertial", docs/physics.md "Inertial dynamics"): disks of
// mass rho pi R^2 and moment of inertia m R^2 / 2 under the same contact laws and Stokes drag
// as the overdamped step, plus a normal dashpot that sets the restitution coefficient e.
//
// Scheme: leapfrog (velocity Verlet in its kick-drift form). The stored velocities are those
// of the half step: V_{n+1/2} from V_{n-1/2} and the forces at the positions x_n, then
// x_{n+1} = x_n + V_{n+1/2} dt. That is the order of the overdamped step (forces, velocities,
// positions), so contacts, boundaries, the lagged contact power and checkpoints work
// unchanged, at one force pass per step. The drag is taken implicitly (backward Euler):
//   m (V_{n+1/2} - V_{n-1/2}) / dt = F_n - eta0 c_d (V_{n+1/2} - V^a),
// which is stable for any m and reduces to the overdamped step exactly as m -> 0 (St -> 0).
// The dashpot uses V_{n-1/2} (explicit), so e carries an O(dt / t_collision) error.
// Shear only: preparation always runs the overdamped step (no gravity here); the first shear
// step takes V_{-1/2} = V^a, omega^a (startOnAffineFlow): the shear starts on the affine flow.
#pragma once
#include <vector>

#include "engine/physics/integrators.h"

namespace shearlab {

struct InertialMaterial {
  double density = 1.0;      // rho: mass per disk area
  double restitution = 1.0;  // e of a normal collision (dashpot off at 1)
  double dragScale = 1.0;    // tests only: 0 switches the Stokes drag off (energy conservation)
  bool startOnAffineFlow = false;  // this step's V_{-1/2} is V^a (the first step of the shear)
};

class InertialExplicit final : public Integrator {
 public:
  void setMaterial(const InertialMaterial& m) { material_ = m; }
  const InertialMaterial& material() const { return material_; }
  StepRecord step(State& s, NeighborList& nl, Boundary* boundary, const StepInputs& in) override;

 private:
  InertialMaterial material_;
  std::vector<double> dashpot_;  // per pair: dashpot force on the partner along n (this step)
};

}  // namespace shearlab
