// The adaptive shear step (scene field adaptive_dt, physics/adaptive_step.h): the split of a
// step, substeps well inside the explicit stability limit, the displacement bound, the energy
// balance of each sample with the substeps weighted, the Lees-Edwards box, convergence to a
// fixed small step, the implicit step, a run restored mid-shear, and the scene checks.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/io/binary_io.h"
#include "engine/physics/adaptive_step.h"
#include "engine/physics/inertia.h"
#include "engine/physics/inertial_observables.h"
#include "engine/run/guards.h"
#include "preset_errors.h"
#include "test_support.h"

namespace shearlab {
namespace {

Scene adaptiveScene(double dtFactor, double mu = 0.5, double J = 0.01, int64_t N = 150) {
  Scene sc = testing::quickScene(N, mu, J, 0.6);
  sc.adaptive_dt = true;
  sc.dt_factor = dtFactor;
  sc.max_affine_step = 100;  // the step is dt_factor's, not the large-J cap's
  sc.preshear_strain = 0.1;
  return sc;
}

TEST(AdaptiveStep, SplitsIntoTheFewestEqualPartsWithinItsBudget) {
  SubstepBounds b;
  EXPECT_EQ(nextSubstep(1.0, b, 100), 1.0) << "no bound: the whole step";
  b.stability = 0.3;
  EXPECT_DOUBLE_EQ(nextSubstep(1.0, b, 100), 0.25) << "4 parts of at most 0.3";
  b.displacement = 0.1;
  EXPECT_DOUBLE_EQ(nextSubstep(1.0, b, 100), 0.1) << "the tighter bound";
  EXPECT_DOUBLE_EQ(nextSubstep(1.0, b, 4), 0.25) << "no more parts than the budget";
  EXPECT_EQ(nextSubstep(1.0, b, 1), 1.0) << "no budget left: what remains";
  b.displacement = 0;
  EXPECT_DOUBLE_EQ(nextSubstep(1.0, b, 1000), 1e-3) << "a collapsed bound takes the budget";
  b.displacement = NAN;
  EXPECT_EQ(nextSubstep(1.0, b, 100), 1.0) << "a NaN bound is no bound (the guards judge)";
  b = SubstepBounds{};
  b.stability = 2.0;
  EXPECT_EQ(nextSubstep(1.0, b, 100), 1.0) << "it fits";
}

// Runs `rounds` of `steps` steps with only the stability bound binding, and measures dt
// lambda_max independently (a long power iteration) after each round: the worst of those, and
// the most substeps of a step (from round `countFrom` on; round 0's first step measures the
// speeds in short substeps).
struct StabilityRun {
  double worst = 0;
  int most = 0;
};
StabilityRun runStabilityBound(Scene sc, int rounds, int steps, int countFrom) {
  sc.adaptive_displacement = 100;
  Simulation sim(sc);
  sim.finishPreparation();
  StabilityRun run;
  for (int k = 0; k < rounds && !sim.done(); ++k) {
    for (int i = 0; i < steps && !sim.done(); ++i) {
      sim.advance(1);
      if (k >= countFrom) run.most = std::max(run.most, sim.substeps());
    }
    EXPECT_EQ(checkState(sim), std::nullopt) << "round " << k;
    run.worst = std::max(run.worst, explicitStability(sim, 100).dtLambda);
  }
  return run;
}

TEST(AdaptiveStep, SubstepsStayWellInsideTheStabilityLimit) {
  // dt_factor 3 is 8x past the explicit limit. Every substep is chosen for dt lambda_max <=
  // adaptive_stability from the mode at the start of its step; measured independently after
  // each step (a long power iteration), dt lambda_max stays below 1.5 adaptive_stability
  // (contacts that switch between sticking and sliding within a step move lambda_max by up to
  // ~30%) and below the explicit limit 2. The run stays finite, within its overlap bound, and
  // the step is split into several substeps.
  for (double stability : {0.5, 1.0, 1.3}) {
    Scene sc = adaptiveScene(3.0);
    sc.adaptive_stability = stability;
    const StabilityRun run = runStabilityBound(sc, 60, 20, 0);
    EXPECT_LT(run.worst, 1.5 * stability) << "adaptive_stability " << stability;
    EXPECT_LT(run.worst, 2.0);
    EXPECT_GT(run.worst, 0.7 * stability) << "the bound is not wasteful";
    EXPECT_GE(run.most, 3) << "dt_factor 3 is split";
  }
}

TEST(AdaptiveStep, DisplacementBoundSplitsFastSteps) {
  // At a large J the disks move fast: a tight displacement bound takes more substeps per step
  // than a loose one, and no substep moves a contact point much further than the bound (it is
  // predicted from the substep before).
  auto run = [](double displacement, double& moved) {
    Scene sc = adaptiveScene(0.05, 0.5, 0.1);
    sc.adaptive_displacement = displacement;
    Simulation sim(sc);
    sim.finishPreparation();
    int64_t substeps = 0;
    moved = 0;
    for (int k = 0; k < 300; ++k) {
      sim.advance(1);
      substeps += sim.substeps();
      moved = std::max(moved, sim.lastStep().maxMove / sc.Delta);
    }
    return substeps;
  };
  double movedTight = 0, movedLoose = 0;
  const int64_t tight = run(0.02, movedTight), loose = run(100, movedLoose);
  EXPECT_EQ(loose, 301) << "a loose bound splits only the first step, which measures speeds";
  EXPECT_GT(tight, 2 * loose);
  EXPECT_LT(movedTight, 2 * 0.02) << "in overlap scales: tight " << movedTight << ", loose "
                                  << movedLoose;
  EXPECT_GT(movedLoose, movedTight);
}

TEST(AdaptiveStep, EnergyBalanceClosesWithWeightedSubsteps) {
  // P_ext = D_visc + D_normal + D_slid + D_roll exactly for the explicit step, sample by
  // sample: with substeps of varying length each enters its sample by its share of dt, the
  // lagged contact power by the share of the substep it belongs to. A wrong weight leaves a
  // residual of the order of the contact power.
  Scene sc = adaptiveScene(2.0);
  sc.adaptive_displacement = 0.3;
  Simulation sim(sc);
  sim.finishPreparation();
  int changes = 0, last = 0;
  while (!sim.done()) {
    sim.step();
    changes += sim.substeps() != last;
    last = sim.substeps();
    if (!sim.sampleDue()) continue;
    const Sample& s = sim.takeSample();
    const double scale = std::abs(s.P_ext) + std::abs(s.D_visc) + std::abs(s.D_normal) +
                         std::abs(s.D_slid) + std::abs(s.D_roll);
    ASSERT_NEAR((s.P_ext - s.D_visc - s.D_normal - s.D_slid - s.D_roll) / scale, 0.0, 1e-10)
        << "strain " << s.strain;
  }
  EXPECT_GT(changes, 3) << "the substep count changes during the run";
  EXPECT_NEAR(sim.strain(), double(sim.shearSteps()) * sc.gammaDot() * sc.dt(), 1e-9)
      << "substeps add up to whole steps";
}

Scene inertialAdaptiveScene(double dtFactor, double density) {
  Scene sc = adaptiveScene(dtFactor);
  sc.integrator = IntegratorKind::Inertial;
  sc.density = density;
  sc.restitution = 0.5;
  return sc;
}

TEST(AdaptiveStep, InertialSubstepsStayInsideTheirStabilityLimit) {
  // The inertial step is stable below dt^2 K < 4 m + 2 c_d dt: light disks (rho = 1) at
  // dt_factor 10 are far past it, heavy ones (rho = 1000) about at it. Measured independently
  // after each round with the masses at the substep's own length, dt lambda_max stays below
  // the explicit limit 2; the light disks' steps are split into several substeps, the heavy
  // ones' at most in two (after the first step, which measures the speeds).
  for (double density : {1.0, 1000.0}) {
    Scene sc = inertialAdaptiveScene(10.0, density);
    sc.restitution = 1;  // no dashpots: the masses' bound alone
    const StabilityRun run = runStabilityBound(sc, 40, 10, 1);
    EXPECT_LT(run.worst, 1.5 * sc.adaptive_stability) << "rho " << density;
    EXPECT_LT(run.worst, 2.0);
    if (density == 1.0)
      EXPECT_GE(run.most, 4) << "far past the limit: split";
    else
      EXPECT_LE(run.most, 2) << "about at the limit";
  }
}

TEST(AdaptiveStep, InertialDashpotsKeepTheirMargin) {
  // The dashpots act with the last velocities: a heavy pair at restitution 0.1 (damping ratio
  // 0.59) and dt lambda_max = 1.5 has a spectral radius of ~1.6 per substep. The bound takes
  // them into account (dampedStability, whose margin identity is checked first): with them
  // the step is split where without them (restitution 1) it is not, and the run stays finite
  // and within its overlap bound.
  EXPECT_DOUBLE_EQ(dampedStability(1.3, 0.0), 1.3);
  for (double restitution : {0.1, 0.5}) {
    const double s = dampedStability(1.5, dampingRatio(restitution));
    EXPECT_NEAR(s + 2 * std::sqrt(2.0) * dampingRatio(restitution) * std::sqrt(s), 1.5, 1e-12);
  }
  auto mostSubsteps = [](double restitution) {
    Scene sc = inertialAdaptiveScene(10.0, 1000.0);
    sc.restitution = restitution;
    sc.adaptive_stability = 1.5;
    return runStabilityBound(sc, 30, 20, 1).most;
  };
  const int damped = mostSubsteps(0.1), elastic = mostSubsteps(1.0);
  EXPECT_GT(damped, elastic) << "the dashpots' share shortens the substeps";
  EXPECT_GE(damped, 2);
}

// Kinetic energy of the free disks, lab frame (what the inertial step's kineticChange counts).
double freeKineticEnergy(const Simulation& sim) {
  const Scene& sc = sim.scene();
  return kineticEnergy(sim.state(), sc.density, sc.mu_p > 0, sc.gammaDot(),
                       sim.state().walls.yBottom, sim.dt())
      .total;
}

TEST(AdaptiveStep, OnlyTheShearsFirstSubstepStartsOnTheAffineFlow) {
  // A step's kinetic change, summed over its substeps, is the change of the disks' kinetic
  // energy over the step when each substep goes on from the one before: from the last step's
  // end for every step after the first, and from the affine flow V^a = gamma_dot (y - y_b),
  // omega^a = -gamma_dot / 2 for the first. A substep restarted on the affine flow breaks it.
  Scene sc = inertialAdaptiveScene(2.0, 10.0);
  sc.adaptive_displacement = 0.05;  // several substeps per step
  sc.preshear_strain = 0;           // no dilation in the affine flow
  Simulation sim(sc);
  sim.finishPreparation();
  const Particles& p = sim.state().p;
  const double gd = sc.gammaDot(), yb = sim.state().walls.yBottom;
  double affine = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    const double vx = gd * (p.y[i] - yb), wa = -0.5 * gd;
    affine += 0.5 * diskMass(sc.density, p.R[i]) * vx * vx +
              0.5 * diskMomentOfInertia(sc.density, p.R[i]) * wa * wa;
  }
  double before = affine;
  int most = 0;
  for (int k = 0; k < 30; ++k) {
    sim.step();
    if (sim.sampleDue()) sim.takeSample();
    most = std::max(most, sim.substeps());
    const double after = freeKineticEnergy(sim);
    ASSERT_NEAR(sim.lastStep().kineticChange, after - before,
                1e-10 * (std::abs(after) + std::abs(before)))
        << "step " << k << ", " << sim.substeps() << " substeps";
    before = after;
  }
  EXPECT_GE(most, 3) << "the steps must be split";
}

TEST(AdaptiveStep, InertialBalanceClosesWithWeightedSubsteps) {
  // Sample by sample, P_ext = D_visc + D_normal + D_slid + D_roll + D_coll + dE_kin/dt + D_int
  // to rounding with substeps of varying length: the powers enter by their share of dt, the
  // kinetic energy changes by their sum over the interval's steps of dt. A tight displacement
  // bound splits the steps; the non-affine speeds it needs are the inertial step's own.
  Scene sc = inertialAdaptiveScene(2.0, 10.0);
  sc.adaptive_displacement = 0.05;
  Simulation sim(sc);
  sim.finishPreparation();
  int most = 0, samples = 0;
  while (!sim.done()) {
    sim.step();
    most = std::max(most, sim.substeps());
    if (!sim.sampleDue()) continue;
    const Sample& s = sim.takeSample();
    ++samples;
    ASSERT_GT(s.D_coll, 0.0) << "strain " << s.strain;
    ASSERT_NEAR(testing::inertialSampleImbalance(s), 0.0, 1e-10) << "strain " << s.strain;
  }
  EXPECT_GT(samples, 5);
  EXPECT_GE(most, 3) << "the displacement bound splits steps";
  EXPECT_NEAR(sim.strain(), double(sim.shearSteps()) * sc.gammaDot() * sc.dt(), 1e-9);
}

TEST(AdaptiveStep, LeesEdwardsBoxClosesItsBalanceAndStaysStable) {
  // The bulk box: its barostat and sheared images advance by each substep like the walls do;
  // the sample balance closes and the substeps stay inside the stability limit.
  Scene sc = adaptiveScene(2.0, 0.5, 0.05);
  sc.boundary = BoundaryKind::LeesEdwards;
  sc.preshear_strain = 0.2;
  Simulation sim(sc);
  sim.finishPreparation();
  int samples = 0, most = 0;
  double worst = 0;
  while (!sim.done()) {
    sim.step();
    most = std::max(most, sim.substeps());
    if (!sim.sampleDue()) continue;
    const Sample& s = sim.takeSample();
    ++samples;
    ASSERT_EQ(checkState(sim), std::nullopt);
    worst = std::max(worst, explicitStability(sim, 100).dtLambda);
    const double scale = std::abs(s.P_ext) + std::abs(s.D_visc) + std::abs(s.D_normal) +
                         std::abs(s.D_slid) + std::abs(s.D_roll);
    ASSERT_NEAR((s.P_ext - s.D_visc - s.D_normal - s.D_slid - s.D_roll) / scale, 0.0, 1e-10)
        << "strain " << s.strain;
  }
  EXPECT_GT(samples, 5);
  EXPECT_GT(most, 3);
  EXPECT_LT(worst, 1.5 * sc.adaptive_stability);
}

TEST(AdaptiveStep, ConvergesToTheFixedSmallStep) {
  // From the same prepared packing, over the same shear, the adaptive step's positions differ
  // from a fixed step 10x below the explicit default by much less than the overlap scale, and
  // the difference shrinks with adaptive_stability (a smaller substep).
  Scene base = testing::quickScene(150, 0.5, 0.01, 1.0);  // the large-J cap does not bind
  base.preshear_strain = 0;
  Simulation prepared(base);
  prepared.finishPreparation();
  const int64_t steps = 20;  // of dt_factor 1: 2000 of dt_factor 0.01
  Scene fine = base;
  fine.dt_factor = 0.01;
  Simulation reference(fine, prepared.state());
  reference.advance(100 * steps);
  auto separation = [&](double stability) {
    Scene sc = base;
    sc.adaptive_dt = true;
    sc.dt_factor = 1.0;
    sc.adaptive_stability = stability;
    sc.adaptive_displacement = 100;  // only the stability bound binds
    Simulation sim(sc, prepared.state());
    sim.advance(steps);
    EXPECT_NEAR(sim.strain(), reference.strain(), 1e-12);
    return testing::largestSeparation(sim, reference);
  };
  const double coarse = separation(1.0), finer = separation(0.25);
  EXPECT_LT(coarse, 0.5 * base.Delta);
  EXPECT_GT(coarse / finer, 2.0) << "coarse " << coarse << " finer " << finer;
}

TEST(AdaptiveStep, ImplicitStepIsDisplacementLimited) {
  // The implicit step is stable at any dt: only the displacement bound splits it, and at
  // dt_factor 50 it does, keeping the run within its overlap bound.
  Scene sc = adaptiveScene(50.0, 0.5, 1e-3);
  sc.integrator = IntegratorKind::OverdampedImplicit;
  sc.adaptive_displacement = 0.5;
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(1);  // its first substep (1e-3 dt) measures the speeds: split whatever the bound
  int most = 0;
  for (int k = 0; k < 40; ++k) {
    sim.advance(1);
    ASSERT_EQ(checkState(sim), std::nullopt) << "step " << k;
    most = std::max(most, sim.substeps());
  }
  EXPECT_GT(most, 1) << "the displacement bound splits later steps too";
}

TEST(AdaptiveStep, RestoredRunContinuesBitIdentically) {
  // The last substep's length, weight and speed are part of the checkpoint.
  Scene sc = adaptiveScene(2.0);
  sc.adaptive_displacement = 0.3;
  Simulation a(sc);
  a.finishPreparation();
  a.advance(150);
  BinaryWriter out;
  a.save(out);
  const std::vector<char> saved = out.bytes();
  BinaryReader in(saved.data(), saved.size());
  std::unique_ptr<Simulation> b = Simulation::restore(sc, in, 1);
  a.advance(150);
  b->advance(150);
  ASSERT_EQ(a.samples().size(), b->samples().size());
  for (size_t k = 0; k < a.samples().size(); ++k) {
    EXPECT_EQ(a.samples()[k].mu, b->samples()[k].mu) << k;
    EXPECT_EQ(a.samples()[k].energy_residual, b->samples()[k].energy_residual) << k;
  }
  EXPECT_EQ(a.snapshot()->checksum, b->snapshot()->checksum);
}

TEST(AdaptiveStep, PreparesAtTheDefaultStep) {
  // The adaptive step is the shear's: preparation steps at the fixed default, as the implicit
  // scene's does, whatever the longest step dt_factor allows.
  const Scene sc = adaptiveScene(3.0);
  Simulation sim(sc);
  const double defaultStep = 0.1 * kViscosity * kDragCoefficient / sc.kn();
  EXPECT_DOUBLE_EQ(sim.dt(), defaultStep);
  sim.finishPreparation();
  EXPECT_GT(sim.prepSteps(), 0);
  EXPECT_DOUBLE_EQ(sim.stepDt(), defaultStep) << "the integrator's last preparation step";
}

TEST(AdaptiveStep, SceneChecks) {
  EXPECT_NE(presetErrorOf(R"({"dt_factor": 3})").find("adaptive_dt"), std::string::npos)
      << "a large explicit dt_factor names the adaptive step";
  EXPECT_EQ(presetErrorOf(R"({"dt_factor": 3, "adaptive_dt": true})"), "");
  EXPECT_EQ(presetErrorOf(R"({"adaptive_dt": true, "integrator": "inertial"})"), "");
  EXPECT_EQ(presetErrorOf(R"({"adaptive_dt": true, "boundary": "lees_edwards"})"), "");
  EXPECT_NE(presetErrorOf(R"({"adaptive_stability": 0.5})").find("apply only with 'adaptive_dt'"),
            std::string::npos);
  EXPECT_NE(presetErrorOf(R"({"adaptive_dt": true, "adaptive_stability": 1.8})")
                .find("adaptive_stability"),
            std::string::npos);
}

}  // namespace
}  // namespace shearlab
