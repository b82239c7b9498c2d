// A validated scene: every physical and protocol parameter of one run, in the units of
// docs/physics.md (D = 1, eta0 = 1, p = 1). Built from a preset by io/preset.*; the engine
// only ever sees values that passed validateScene().
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace shearlab {

enum class SizeDistribution { Uniform, Bidisperse };
enum class Preparation { Sediment, Direct };
enum class InitialLayout { Lattice, Random };
enum class IntegratorKind { OverdampedExplicit, Inertial, OverdampedImplicit };
enum class ImplicitSolver { ConjugateGradient, Cholesky };
enum class BoundaryKind { Walls, LeesEdwards };

// Drag coefficient of the study: c_d = 3 pi / (1 - phi0), phi0 = 0.76.
inline constexpr double kPhi0 = 0.76;
inline constexpr double kDragCoefficient = 3.0 * M_PI / (1.0 - kPhi0);
inline constexpr double kPressure = 1.0;   // unit of stress
inline constexpr double kViscosity = 1.0;  // eta0, unit of viscosity

struct Scene {
  std::string name = "scene";  // preset file stem; not a physical parameter
  std::string description;

  // Physics
  int64_t N = 1000;  // free disks; wall grains come on top
  uint64_t seed = 1;
  double mu_p = 0.3;
  double J = 1e-2;      // imposed viscous number = gamma_dot (p = eta0 = 1)
  double Delta = 1e-3;  // p / k_n
  double strain = 10.0;
  double dt_factor = 0.1;  // dt = dt_factor * eta0 c_d / k_n
  // At large J the contact step would shear neighbours past each other by more than the overlap
  // scale: the shear step is capped so that gamma_dot dt <= max_affine_step * Delta.
  double max_affine_step = 0.5;
  // Adaptive shear step (physics/adaptive_step.h): each step of dt is filled with substeps in
  // which the fastest disk moves at most adaptive_displacement Delta D and, explicitly,
  // dt lambda_max stays at most adaptive_stability. dt_factor is then the longest step.
  bool adaptive_dt = false;
  double adaptive_displacement = 0.5;
  double adaptive_stability = 1.0;

  // Geometry
  double aspect = 1.0;  // L_x / H for the auto box
  double Lx = 0.0;      // 0: from aspect
  SizeDistribution size_distribution = SizeDistribution::Uniform;
  double d_min = 0.8, d_max = 1.2;                // uniform diameters (before normalisation)
  double size_ratio = 1.4, large_fraction = 0.5;  // bidisperse
  double wall_thickness = 2.0;                    // 1 D strips have holes free disks pass through
  double wall_drag = 1.0;                         // eta_w = wall_drag * eta0 c_d * N_topwall
  double bulk_margin = 3.0;

  // Preparation
  Preparation preparation = Preparation::Direct;
  InitialLayout initial_layout = InitialLayout::Random;
  double initial_phi = 0.0;             // direct preparation only; 0: estimated flow phi
  double sediment_overlap = 0.05;       // gravity expressed as the bottom layer's overlap k_n h
  double prep_max_displacement = 0.05;  // cap per step while preparing, in D
  // Start-up pre-shear: the first preshear_strain of shear, with the gap following the
  // pressure affinely (see docs/physics.md); its samples never enter a steady window.
  double preshear_strain = 2.0;
  // Barostat response then: d ln H / d strain = preshear_rate (p_top - p) / p.
  double preshear_rate = 0.25;
  // Lees-Edwards box barostat: d ln H / d strain = barostat_rate (p_measured - p) / p.
  double barostat_rate = 0.25;
  bool until_steady = false;  // stop as soon as the steady-state criterion is met
  // Live edits at set strains, "STRAIN FIELD=VALUE; ..." (io/schedule.h): a run in stages.
  std::string schedule;

  // Numerics and sampling
  IntegratorKind integrator = IntegratorKind::OverdampedExplicit;
  double density = 1.0;      // inertial: rho, disk mass rho pi R^2 [eta0^2 / (p D^2)]
  double restitution = 0.5;  // inertial: normal restitution coefficient e of a collision
  // Implicit: the linear solver of each step and its tolerance (conjugate gradient only).
  ImplicitSolver implicit_solver = ImplicitSolver::ConjugateGradient;
  double implicit_tolerance = 1e-3;
  int64_t implicit_rounds = 3;  // solves per step that settle the contacts' states
  BoundaryKind boundary = BoundaryKind::Walls;
  double skin = 0.2;
  double sample_every = 0.05;    // strain between samples
  double rigidity_every = 0.0;   // strain between pebble-game analyses at samples; 0: off
  double transient_block = 2.0;  // strain per block when detecting the start-up transient
  double error_block = 1.0;      // strain per block for error bars
  double max_overlap = 0.1;      // numerical guard on h / D
  double checkpoint_seconds = 300.0;

  // Derived
  double kn() const { return kPressure / Delta; }
  double kt() const { return 0.5 * kn(); }
  double gammaDot() const { return J * kPressure / kViscosity; }
  // The step set by the contact time (the shear step below the cap).
  double contactDt() const { return dt_factor * kViscosity * kDragCoefficient / kn(); }
  // Preparation always steps explicitly at a fixed step: an implicit or adaptive scene's
  // larger dt_factor is not used there.
  double preparationDt() const;
  // The shear step: the contact step, or less where the affine cap binds (J > ~0.13 by default).
  double dt() const;
  bool friction() const { return mu_p > 0.0; }
  bool inertial() const { return integrator == IntegratorKind::Inertial; }
  bool implicit() const { return integrator == IntegratorKind::OverdampedImplicit; }
  int64_t stepsPerStrain() const;
  int64_t shearSteps() const;
  int64_t stepsPerSample() const;
};

// Problems that no single field shows: each message names the fields involved.
std::vector<std::string> checkSceneConsistency(const Scene& scene);

// Estimated peak memory of a run in bytes, so huge N is refused before allocation.
double estimatedMemoryBytes(const Scene& scene);

}  // namespace shearlab
