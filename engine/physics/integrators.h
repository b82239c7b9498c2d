// Time integration behind one interface. An integrator performs a whole step: contact forces,
// external fields, boundary velocities, particle velocities, energies, positions. The
// overdamped explicit scheme solves force and torque balance for the velocities directly:
//   V = V^a + F / (eta0 c_d),  omega = omega^a + tau / ((4/3) eta0 c_d R^2).
#pragma once
#include "engine/physics/boundaries.h"
#include "engine/physics/contacts.h"
#include "engine/physics/drag.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"

namespace shearlab {

// Gravity and a flat frictionless floor at y = 0: preparation only.
struct Sedimentation {
  double gravity = 0;  // force per unit disk area, along -y
  double floorKn = 0;  // stiffness of the floor
};

struct StepInputs {
  double dt = 0;
  // The previous step's dt, by which the force pass advances the tangential springs with the
  // stored velocities (those velocities moved the disks over it); 0: the same as dt. It
  // differs between adaptive substeps, at the shear's first step when the preparation stepped
  // at another dt (implicit scenes, the large-J cap), and after an edit that changes dt.
  double previousDt = 0;
  double gammaDot = 0;
  ContactLaw law;
  const Sedimentation* sedimentation = nullptr;  // only while preparing
  double maxDisplacement = 0;                    // > 0: cap per step (preparation)
  bool previousValid = false;                    // stored velocities belong to the last step
  bool holdTopWall = false;                      // the gap stays fixed (overlap relaxation)
  // Pre-shear barostat: the affine flow follows the top wall's motion, V^a_y = (y - y_b)
  // dH/dt / H, so the packing dilates or compacts as a whole against the wall's drag alone,
  // and the wall answers the mean of both walls' pressures (the bulk's, not the top layer's).
  bool affineDilation = false;
  double pressure = 0;  // imposed p, for the pre-shear barostat
  int threads = 1;
  PairPass pairPass = PairPass::Automatic;  // the force pass's kernel (tests force one)
};

struct StepRecord {
  ContactPower previousContacts;  // contact power of the step before this one (lagged)
  WallForces walls;
  double P_ext = 0;     // power injected by the boundaries
  double D_visc = 0;    // viscous dissipation, exact form
  double gap = 0;       // H at the start of the step
  double maxDisp2 = 0;  // largest squared non-affine displacement since the neighbour build
  // Largest non-affine speed of a contact point of a free disk, |u| + R |domega| (bounded by
  // the largest of each): what the adaptive step's displacement bound predicts from.
  double maxSpeed = 0;
  double maxMove = 0;  // maxSpeed dt: of one substep, the largest over an adaptive step's
  // Inertial mode only (zero otherwise): collisional (dashpot) dissipation, the change of the
  // kinetic energy over the step, and the scheme's own term sum m |dV|^2 / (2 dt) + rotation,
  // so that P_ext = D_visc + D_cont + D_coll + kineticChange / dt + D_int exactly.
  double D_coll = 0;
  double kineticChange = 0;
  double D_int = 0;
};

// The boundary part of a step, shared by the integrators: after the force pass, the wall
// forces and velocities, the affine flow they imply, and P_ext, into `rec`.
AffineFlow applyBoundary(State& s, Boundary* boundary, const StepInputs& in, StepRecord& rec);
// The dt the force pass advances the stored springs by (StepInputs::previousDt).
inline double laggedDt(const StepInputs& in) {
  return in.previousDt > 0 ? in.previousDt : in.dt;
}

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual StepRecord step(State& s, NeighborList& nl, Boundary* boundary, const StepInputs& in) = 0;
};

class OverdampedExplicit final : public Integrator {
 public:
  StepRecord step(State& s, NeighborList& nl, Boundary* boundary, const StepInputs& in) override;
};

}  // namespace shearlab
