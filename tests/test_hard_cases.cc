// Hard scenes (docs/reliability.md): extreme friction, extreme J, very stiff contacts at and
// beyond the stability edge of the explicit step, a heavily overlapping start, near jamming,
// tiny boxes and a 1:3 size mix. Each runs in seconds and asserts finite state, bounded
// overlaps, the exact power identity at every step and a neighbour list that misses nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "engine/io/preset.h"
#include "engine/physics/prepare.h"
#include "hard_case_support.h"

namespace shearlab {
namespace {

using testing::expectHealthy;
using testing::runChecked;

TEST(HardCases, VeryHighFrictionRollsStably) {
  // mu_p = 10: the rolling regime; hardly any contact reaches the Coulomb cap. (Start-up
  // overlaps grow with J: 0.04 D at J = 0.01, 0.09 D at J = 0.05.)
  Simulation sim(testing::quickScene(150, 10.0, 0.01, 0.5));
  sim.finishPreparation();
  const auto r = runChecked(sim, sim.shearSteps());
  expectHealthy(r, 0.05);
  double sliding = 0, contacts = 0;
  for (const Sample& s : sim.samples()) sliding += s.sliding_contacts, contacts += s.bulk_contacts;
  ASSERT_GT(contacts, 1000);
  EXPECT_LT(sliding / contacts, 0.03) << "chi of the rolling regime";
  for (const Sample& s : sim.samples()) EXPECT_GE(s.D_slid, 0.0) << "strain " << s.strain;
}

TEST(HardCases, FrictionlessDisksSpinExactlyWithTheFlow) {
  Simulation sim(testing::quickScene(150, 0.0, 0.05, 1.0));
  sim.finishPreparation();
  const auto r = runChecked(sim, sim.shearSteps());
  expectHealthy(r, 0.05);
  EXPECT_TRUE(sim.neighbors().xi.empty()) << "no tangential state at mu_p = 0";
  const Particles& p = sim.state().p;
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.tq[i], 0.0) << "disk " << p.id[i];
    if (p.isFree(i)) {
      EXPECT_EQ(p.w[i], -0.5 * sim.scene().gammaDot()) << "disk " << p.id[i];
    }
  }
  for (const Sample& s : sim.samples()) {
    EXPECT_EQ(s.chi, 1.0);
    EXPECT_EQ(s.D_slid + s.D_roll, 0.0) << "no tangential dissipation";
  }
}

TEST(HardCases, QuasiStaticJ1e6HoldsThePressure) {
  // J = 1e-6: 4e-9 strain per step, so the run is short in strain; the point is that the
  // packing stays balanced: the grains push the top wall with the imposed p and it settles.
  Scene sc = testing::quickScene(200, 0.5, 1e-6, 1.0);
  sc.preparation = Preparation::Sediment;  // a consolidated pile (see docs/reliability.md)
  sc.preshear_strain = 0;  // the model's wall (the pre-shear barostat holds the walls' mean)
  Simulation sim(sc);
  sim.finishPreparation();
  const double Lx = sim.state().Lx, vyStart = std::abs(sim.state().walls.topVy);
  double pTop = 0;
  int n = 0;
  const int steps = 20000;
  testing::CheckedRun r;
  for (int k = 0; k < steps; k += 100) {
    const auto part = runChecked(sim, 100);
    ASSERT_FALSE(part.guard) << *part.guard;
    r.identityError = std::max(r.identityError, part.identityError);
    if (k >= steps / 2) pTop += sim.lastStep().walls.topY / Lx, ++n;
  }
  EXPECT_LT(r.identityError, testing::kIdentityTolerance);
  EXPECT_NEAR(pTop / n, kPressure, 0.02) << "top wall pressure, 2% tolerance";
  EXPECT_LT(std::abs(sim.state().walls.topVy), 0.2 * vyStart) << "the wall settles";
  EXPECT_LT(explicitStability(sim).dtLambda, 2.0);
  EXPECT_FALSE(checkState(sim));
}

TEST(HardCases, FluidLikeJ1KeepsEveryContactUnderLargeMotion) {
  // J = 1: the affine motion per step is ~4 Delta and disks collide rather than roll; the
  // neighbour list must still hold every touching pair. Viscous forces are ~c_d = 39 times
  // the pressure's, so the contacts must be stiffer (Delta = 1e-4) and the start loose
  // (phi = 0.5, near the dilute flow) to stay rigid: see the next test for what else happens.
  Scene sc = testing::quickScene(150, 0.5, 1.0, 10.0);
  sc.initial_phi = 0.5;
  sc.Delta = 1e-4;
  sc.max_affine_step = 10;  // lifts the large-J cap on the step (0.5 Delta by default)
  Simulation sim(sc);
  sim.finishPreparation();
  const int64_t builds = sim.neighbors().builds;
  const auto r = runChecked(sim, sim.shearSteps());
  expectHealthy(r, 0.05);
  EXPECT_GT(r.nonAffineStep, 5 * sc.Delta) << "non-affine motion per step well beyond Delta D";
  EXPECT_GT(sim.neighbors().builds - builds, 20) << "the skin criterion rebuilds the list";
  ASSERT_GE(sim.samples().size(), 100u);
}

TEST(HardCases, FluidLikeJ1FromADenseStartStopsWithAPhysicalDiagnosis) {
  // From phi = 0.78 the packing must dilate before it can flow at J = 1; meanwhile viscous
  // forces of ~100 p D load the contacts (Delta = 1e-3) to h > 0.1 D. The guard stops the run
  // and says the step is stable, so the cure is stiffer contacts or a looser start, not dt.
  Simulation sim(testing::quickScene(150, 0.5, 1.0, 2.0));
  sim.finishPreparation();
  const auto r = runChecked(sim, sim.shearSteps());
  ASSERT_TRUE(r.guard) << "a dense start at J = 1 overloads the contacts";
  EXPECT_NE(r.guard->find("exceeds max_overlap"), std::string::npos) << *r.guard;
  EXPECT_NE(r.guard->find("The step is stable"), std::string::npos) << *r.guard;
  EXPECT_NE(r.guard->find("lower Delta"), std::string::npos) << *r.guard;
  EXPECT_NE(r.guard->find("at shear step"), std::string::npos) << *r.guard;
}

// Delta = 1e-5: k_n = 1e5, dt = dt_factor c_d / k_n. The stability edge in dt_factor does not
// depend on Delta (dt is in units of the contact time): dt lambda_max = 2 at dt_factor ~0.36
// with friction (lambda_max ~ 5.6 k_n / (eta0 c_d)) and ~0.43 without.
Simulation stiffScene(double mu) {
  Scene sc = testing::quickScene(150, mu, 0.05, 100.0);
  sc.Delta = 1e-5;
  // dt_factor is pushed past the stability edge below: at J = 0.05 the large-J cap on the
  // affine step would bind from dt_factor ~0.25 on and hide the edge, so it is lifted.
  sc.max_affine_step = 100;
  sc.sample_every = 0.002;  // ~500 steps per sample at the default step
  sc.transient_block = sc.error_block = 0.01;
  Simulation sim(sc);
  sim.finishPreparation();
  return sim;
}

void changeStep(Simulation& sim, double dtFactor) {
  Scene sc = sim.scene();
  sc.dt_factor = dtFactor;
  sim.changeParameters(sc);
}

TEST(HardCases, VeryStiffContactsAreStableAtTheDefaultStepAndBelowTheEdge) {
  for (double dtFactor : {0.1, 0.3}) {  // the default, and the largest stable value tested
    Simulation sim = stiffScene(0.5);
    changeStep(sim, dtFactor);
    const auto r = runChecked(sim, 20000);
    SCOPED_TRACE("dt_factor " + std::to_string(dtFactor));
    expectHealthy(r, 0.01);  // h/D <= 1e-2 = 1000 Delta: the rigid limit holds
    EXPECT_GE(r.steps, 20000);
    EXPECT_LT(r.dtLambdaMax, dtFactor == 0.1 ? 0.7 : 1.9) << "margin to the edge";
  }
}

TEST(HardCases, VeryStiffContactsAboveTheEdgeTripTheGuard) {
  // Between the edge and ~1.1 the contacts chatter: bounded, finite, overlaps below 0.1 D,
  // but L is 10x too large. The stability guard stops this at its first check; far beyond
  // the edge the overlaps explode within ~100 steps and the overlap guard stops it.
  for (double mu : {0.0, 0.5}) {
    Simulation sim = stiffScene(mu);
    changeStep(sim, 0.7);
    const auto r = runChecked(sim, 20000);
    ASSERT_TRUE(r.guard) << "mu_p " << mu;
    EXPECT_NE(r.guard->find("explicit time step is unstable"), std::string::npos) << *r.guard;
    EXPECT_NE(r.guard->find("lower dt_factor below"), std::string::npos) << *r.guard;
    EXPECT_LE(r.steps, kStabilityFirstSamples * sim.scene().stepsPerSample())
        << "caught within the first samples";
  }
  // Far beyond it, whichever guard sees it first (the overlaps, a disk thrown through a wall,
  // or the stability check), the diagnosis says the step is unstable and what to lower.
  Simulation sim = stiffScene(0.5);
  changeStep(sim, 1.5);
  const auto r = runChecked(sim, 20000);
  ASSERT_TRUE(r.guard);
  const bool overlapGuard = r.guard->find("exceeds max_overlap") != std::string::npos;
  const bool stabilityGuard = r.guard->find("explicit time step is unstable") != std::string::npos;
  const bool escapeGuard = r.guard->find("escaped through a wall") != std::string::npos;
  EXPECT_TRUE(overlapGuard || stabilityGuard || escapeGuard) << *r.guard;
  if (overlapGuard) {
    EXPECT_NE(r.guard->find("The explicit step is unstable"), std::string::npos) << *r.guard;
  }
  if (!escapeGuard) {
    EXPECT_NE(r.guard->find("lower dt_factor"), std::string::npos) << *r.guard;
  }
}

// Displacement of every free disk over one step, by id, through rebuilds that reorder and
// rewrap the particles.
std::map<int32_t, std::pair<double, double>> freePositions(const State& s) {
  std::map<int32_t, std::pair<double, double>> out;
  for (size_t i = 0; i < s.p.size(); ++i)
    if (s.p.isFree(i)) out[s.p.id[i]] = {s.p.x[i], s.p.y[i]};
  return out;
}

TEST(HardCases, HeavilyOverlappingStartRelaxesWithCappedSteps) {
  Scene sc = testing::quickScene(200, 0.5, 0.01, 1.0);
  sc.initial_layout = InitialLayout::Random;
  sc.initial_phi = 0.9;
  Simulation sim(sc);
  double initialOverlap = 0;  // from the geometry: no force pass has run yet
  {
    const State& s = sim.state();
    for (const auto& [i, j] : bruteForcePairs(s, 0.0)) {
      double dx = s.p.x[j] - s.p.x[i];
      dx -= s.Lx * std::round(dx / s.Lx);
      const double h = s.p.R[i] + s.p.R[j] - std::hypot(dx, s.p.y[j] - s.p.y[i]);
      initialOverlap = std::max(initialOverlap, h);
    }
  }
  ASSERT_GT(initialOverlap, 0.5) << "the start must overlap heavily to be a test";
  const double cap = sc.prep_max_displacement, Lx = sim.state().Lx;
  double largestStep = 0;
  while (sim.phase() == Phase::Relax) {
    const auto before = freePositions(sim.state());
    sim.step();
    ASSERT_FALSE(checkStep(sim)) << *checkStep(sim);
    for (const auto& [id, after] : freePositions(sim.state())) {
      double dx = after.first - before.at(id).first;
      dx -= Lx * std::round(dx / Lx);  // rebuilds wrap x into the box
      largestStep = std::max(largestStep, std::hypot(dx, after.second - before.at(id).second));
    }
    ASSERT_LT(sim.prepSteps(), 300000) << "relaxation does not end";
  }
  EXPECT_LE(largestStep, cap * (1 + 1e-12)) << "displacement per step capped while preparing";
  EXPECT_GT(largestStep, 0.5 * cap) << "the cap was actually reached";
  EXPECT_TRUE(sim.warnings().empty()) << sim.warnings().front();
  double relaxedOverlap = 0;
  for (const PairState& pk : sim.neighbors().pairs)
    relaxedOverlap = std::max(relaxedOverlap, pk.fn);
  EXPECT_LE(relaxedOverlap / sim.contactLaw().kn, 20 * sc.Delta)
      << "relaxed to the pressure's overlaps";
  expectHealthy(runChecked(sim, 5000), 0.05);
}

TEST(HardCases, NearJammingTheTopWallBarelyMoves) {
  // Frictionless, sedimented, J = 1e-4: phi ~ 0.845 and z ~ 4 (isostatic) in the bulk. The
  // wall equation is nearly balanced: F_y = p L_x, and the wall hardly moves against U.
  Scene sc = testing::quickScene(200, 0.0, 1e-4, 1.0);
  sc.preparation = Preparation::Sediment;
  sc.preshear_strain = 0;  // the model's wall (the pre-shear barostat holds the walls' mean)
  sc.sample_every = 0.001;
  sc.transient_block = sc.error_block = 0.005;
  Simulation sim(sc);
  sim.finishPreparation();
  const double U = sc.gammaDot() * sim.state().walls.gap();
  const auto r = runChecked(sim, 25000);
  expectHealthy(r, 20 * sc.Delta);
  const auto& samples = sim.samples();
  ASSERT_GE(samples.size(), 9u);
  for (const Sample& s : samples) {
    EXPECT_GT(s.phi, 0.82) << "near jamming, strain " << s.strain;
    EXPECT_NEAR(s.z, 4.0, 0.3) << "isostatic frictionless network, strain " << s.strain;
  }
  // 0.001-strain samples of 200 disks scatter by ~2% with the 2 D walls.
  EXPECT_NEAR(samples.back().p, kPressure, 0.04) << "top wall holds p within 4%";
  EXPECT_LT(std::abs(sim.state().walls.topVy), 0.2 * U) << "the wall barely moves";
}

TEST(HardCases, TinySystemsAreRefusedWithAClearError) {
  for (int64_t n : {2, 10}) {
    Scene sc = testing::quickScene(n);
    try {
      Simulation sim(sc);
      ADD_FAILURE() << "N = " << n << " built a simulation";
    } catch (const SceneError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("cannot build rough walls"), std::string::npos) << m;
      EXPECT_NE(m.find("'N'"), std::string::npos) << m;
    }
    sc.Lx = 6;  // the narrowest box there is: still too few disks for a 2 D gap
    EXPECT_THROW(Simulation{sc}, SceneError) << "N = " << n << " with Lx = 6";
  }
}

TEST(HardCases, SmallestBuildableSystemRunsStably) {
  // N = 13 in the narrowest box (L_x = 6 D): two cell columns, every pair near the seam.
  Scene sc = testing::quickScene(13, 0.5, 0.05, 1.0);
  sc.Lx = 6;
  sc.bulk_margin = 0;
  Simulation sim(sc);
  sim.finishPreparation();
  EXPECT_EQ(sim.state().p.countKind(Kind::Free), 13u);
  // A layer two disks high between rough walls interlocks hardest: below the guard's 0.1 D.
  expectHealthy(runChecked(sim, sim.shearSteps()), 0.08);
  EXPECT_TRUE(sim.done());
}

TEST(HardCases, PolydisperseOneToThreeStressesTheCellList) {
  // Diameters 0.5 .. 1.5 (1:3): cells are sized by the largest pair, so the small disks
  // crowd them; every touching pair must still be listed.
  Scene sc = testing::quickScene(300, 0.5, 0.01, 0.5);
  sc.d_min = 0.5;
  sc.d_max = 1.5;
  Simulation sim(sc);
  sim.finishPreparation();
  double rMin = 1e9, rMax = 0;
  for (double R : sim.state().p.R) rMin = std::min(rMin, R), rMax = std::max(rMax, R);
  EXPECT_GT(rMax / rMin, 2.8) << "the mix spans close to 1:3";
  expectHealthy(runChecked(sim, sim.shearSteps()), 0.05);
}

}  // namespace
}  // namespace shearlab
