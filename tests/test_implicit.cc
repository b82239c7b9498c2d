// The implicit overdamped step (integrator "overdamped_implicit", docs/physics.md "Implicit
// overdamped step"): its per-step energy identity, agreement with the explicit step as dt -> 0,
// stability far past the explicit limit, its two solvers, thread-count invariance, and the
// scene checks that come with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "engine/run/guards.h"
#include "preset_errors.h"
#include "test_support.h"

namespace shearlab {
namespace {

Scene implicitScene(double dtFactor, double mu = 0.5, double J = 0.05, int64_t N = 150) {
  Scene sc = testing::quickScene(N, mu, J, 1.0);
  sc.integrator = IntegratorKind::OverdampedImplicit;
  sc.dt_factor = dtFactor;
  return sc;
}

TEST(Implicit, EnergyIdentityHoldsAtEveryShearStep) {
  // P_ext = D_visc + D_cont + D_int with this step's numbers, to rounding, in the pre-shear
  // (its lighter wall) and after it, the top wall's height solved with the disks throughout.
  for (double mu : {0.0, 0.5}) {
    Scene sc = implicitScene(2.0, mu);
    sc.preshear_strain = 0.1;
    Simulation sim(sc);
    sim.finishPreparation();
    bool sawPreshear = false, sawModelWall = false;
    for (int k = 0; k < 400; ++k) {
      sawPreshear = sawPreshear || sim.inPreshear();
      sim.advance(1);
      sawModelWall = sawModelWall || !sim.inPreshear();
      const StepRecord& r = sim.lastStep();
      const ContactPower c = sim.lastStepContactPower();
      const double scale = std::abs(r.P_ext) + std::abs(r.D_visc) + std::abs(c.normal) +
                           std::abs(c.sliding) + std::abs(c.rolling) + std::abs(r.D_int);
      ASSERT_NEAR((r.P_ext - r.D_visc - c.total() - r.D_int) / scale, 0.0, 1e-10)
          << "mu_p " << mu << " step " << k;
    }
    EXPECT_TRUE(sawPreshear && sawModelWall);
  }
}

TEST(Implicit, SchemeTermVanishesLikeTheStep) {
  // D_int = sum (F - C u) . V is the dt V.K.V of the linearisation: it shrinks with dt, at
  // most linearly (the implicit step damps the stiff modes' velocities, so a little slower),
  // and it is a small share of P_ext at small steps.
  auto share = [](double dtFactor) {
    Scene sc = implicitScene(dtFactor);
    sc.preshear_strain = 0.1;
    sc.strain = 0.4;
    Simulation sim(sc);
    sim.finishPreparation();
    double dint = 0, power = 0;
    while (!sim.done()) {
      sim.advance(1);
      if (sim.inPreshear() || sim.strain() < 0.2) continue;
      dint += sim.lastStep().D_int, power += sim.lastStep().P_ext;
    }
    return dint / power;
  };
  const double coarse = share(0.4), fine = share(0.1);
  EXPECT_GT(fine, 0.0) << "the scheme dissipates";
  EXPECT_LT(fine, 1e-3);
  EXPECT_GT(coarse / fine, 1.5) << "coarse " << coarse << " fine " << fine;
  EXPECT_LT(coarse / fine, 4.4) << "dt is 4x larger: " << coarse << " fine " << fine;
}

TEST(Implicit, AgreesWithTheExplicitStepAsTheStepShrinks) {
  // Both schemes are first order: from the same prepared packing, over the same shear time,
  // the disks' positions differ by O(dt), much less than the overlap scale Delta.
  auto separation = [](double dtFactor) {
    Scene sc = testing::quickScene(150, 0.5, 0.05, 1.0);
    sc.preshear_strain = 0;
    sc.dt_factor = dtFactor;
    Simulation explicitSim(sc);
    sc.integrator = IntegratorKind::OverdampedImplicit;
    Simulation implicitSim(sc);
    explicitSim.finishPreparation();
    implicitSim.finishPreparation();
    EXPECT_EQ(testing::largestSeparation(explicitSim, implicitSim), 0.0) << "the same preparation";
    const auto steps = std::llround(0.02 / (sc.gammaDot() * sc.dt()));  // strain 0.02
    explicitSim.advance(steps);
    implicitSim.advance(steps);
    return testing::largestSeparation(explicitSim, implicitSim);
  };
  // First order would shrink the gap 4x for a 4x smaller step; contacts that open or close a
  // step apart in the two schemes add jumps, so the test asks for more than 2x.
  const double coarse = separation(0.1), fine = separation(0.025);
  const Scene sc;
  EXPECT_LT(coarse, 0.5 * sc.Delta);
  EXPECT_GT(coarse / fine, 2.0) << "coarse " << coarse << " fine " << fine;
}

TEST(Implicit, StaysFiniteAndBoundedTwentyTimesPastTheExplicitLimit) {
  Scene sc = implicitScene(0.1, 0.5, 1e-3, 200);
  Simulation probe(sc);
  probe.finishPreparation();
  probe.advance(1);
  // The explicit step is stable below dt lambda_max = 2.
  const StabilityEstimate st = explicitStability(probe);
  const double limit = sc.dt_factor * 2.0 / st.dtLambda;
  sc.dt_factor = 20 * limit;
  sc.strain = 0.5;
  sc.preshear_strain = 0.1;
  Simulation sim(sc);
  sim.finishPreparation();
  double worstOverlap = 0, firstGap = sim.state().walls.gap(), gapSpread = 0;
  while (!sim.done()) {
    sim.advance(1);
    ASSERT_FALSE(checkState(sim)) << *checkState(sim);
    for (const PairState& pk : sim.neighbors().pairs)
      worstOverlap = std::max(worstOverlap, pk.fn / sc.kn());
    gapSpread = std::max(gapSpread, std::abs(sim.state().walls.gap() / firstGap - 1));
  }
  EXPECT_GT(sc.dt_factor, 5.0) << "limit " << limit;
  // Bounded, not accurate: a contact that forms during a step is felt only at the next one.
  EXPECT_LT(worstOverlap, 0.05) << "h / D";
  EXPECT_LT(gapSpread, 0.1);
  EXPECT_GT(sim.lastImplicitSolve().iterations, 0);
}

TEST(Implicit, SlidingContactsDissipateAtLargeSteps) {
  // The Coulomb state is decided at the end of the step (stick or slide against the slip), so
  // sliding contacts dissipate even at dt_factor 10. Deciding it at the start instead let a
  // sliding contact's fixed force drive its slip backwards: the contacts chattered, D_slid
  // went strongly negative and mu fell from 0.32 to 0.12 at J = 1e-4.
  Scene sc = implicitScene(10.0, 0.5, 1e-3, 200);
  sc.preshear_strain = 0.1;
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(300);
  double sliding = 0, visc = 0;
  int dissipating = 0;
  const int steps = 400;
  for (int k = 0; k < steps; ++k) {
    sim.advance(1);
    const double slid = sim.lastStepContactPower().sliding;
    sliding += slid, visc += sim.lastStep().D_visc;
    dissipating += slid > 0;
  }
  EXPECT_GT(dissipating, 0.95 * steps);
  EXPECT_GT(sliding, 0.05 * visc) << "sliding " << sliding << " viscous " << visc;
  EXPECT_LE(sim.lastImplicitSolve().solves, sc.implicit_rounds);
}

TEST(Implicit, MoreRoundsLeaveFewerContactsUnsettled) {
  // Each round switches the contacts its solve contradicts; those the last solve still
  // contradicts are left to the next force pass. From the same packing, over the same steps,
  // one round leaves many, the default three a few per step, and eight about as many: a
  // contact contradicted again after its one switch of the step keeps its state.
  Scene sc = implicitScene(10.0, 0.5, 1e-3, 200);
  sc.preshear_strain = 0.1;
  auto unsettledOver = [&](int64_t rounds, int64_t* solves) {
    Scene s = sc;
    s.implicit_rounds = rounds;
    Simulation sim(s);
    sim.finishPreparation();
    sim.advance(100);
    int64_t unsettled = 0;
    *solves = 0;
    for (int k = 0; k < 200; ++k) {
      sim.advance(1);
      unsettled += sim.lastImplicitSolve().unsettled;
      *solves = std::max(*solves, sim.lastImplicitSolve().solves);
    }
    return unsettled;
  };
  int64_t solves1 = 0, solves3 = 0, solves8 = 0;
  const int64_t one = unsettledOver(1, &solves1), three = unsettledOver(3, &solves3),
                eight = unsettledOver(8, &solves8);
  EXPECT_EQ(solves1, 1);
  EXPECT_EQ(solves3, 3) << "some step used all three";
  EXPECT_GT(solves8, 3) << "some step needed more than three";
  EXPECT_GT(one, 0) << "contacts switch state over a step at dt_factor 10";
  EXPECT_LT(three, one / 50) << "one " << one << " three " << three;
  // Beyond three rounds little is left to settle: most of what remains had switched already.
  EXPECT_LT(eight, three + three / 4) << "three " << three << " eight " << eight;
  EXPECT_GT(eight, three / 2) << "three " << three << " eight " << eight;
}

TEST(Implicit, MoreRoundsDoNotMakeContactsChatter) {
  // On the fast route at low J (substeps of ~25 contact times), the work of the imposed shear
  // goes into drag, sliding and rolling, and the normal springs' stored energy: P_ext = D_visc
  // + D_slid + D_roll + dE/dt up to the scheme's D_int, a few percent. A contact that flips
  // between two states round after round moves as the last round assumed, against the state the
  // next force pass finds, and pumps energy through its spring: a round rule that let contacts
  // switch back missed the balance by 6% at three rounds and made D_visc 2,000 P_ext at eight
  // (docs/accuracy.md "Deciding rounds"). One window of 400 steps at 300 disks is chaotic (a
  // rearrangement there put 9% into D_int at one seed of six, 4% at another with rounding
  // alone changed), so the balance is taken over six seeds, each within 12% (measured: at
  // most 3.5%), their mean within 4%. The tangential springs' stored energy is left out.
  for (int64_t rounds : {3, 4, 8}) {
    double meanImbalance = 0;
    const int seeds = 6;
    for (int seed = 1; seed <= seeds; ++seed) {
      Scene sc = implicitScene(30.0, 0.5, 1e-4, 300);
      sc.seed = static_cast<uint64_t>(seed);
      sc.adaptive_dt = true;
      sc.adaptive_displacement = 5;
      sc.implicit_rounds = rounds;
      sc.preshear_strain = 0.05;
      Simulation sim(sc);
      sim.finishPreparation();
      while (sim.inPreshear()) sim.advance(1);
      sim.advance(200);
      // Each step's rates (its substeps weighted) times its length; the contacts' power is the
      // lagged one, a step behind P_ext and D_visc, which shifts the window by one step of 400.
      const double dt = sc.dt();
      const double stored0 = testing::normalElasticEnergy(sim.neighbors(), sc.kn());
      double P = 0, Dvisc = 0, Dcont = 0;
      for (int k = 0; k < 400; ++k) {
        sim.advance(1);
        const StepRecord& r = sim.lastStep();
        P += r.P_ext * dt, Dvisc += r.D_visc * dt;
        Dcont += (r.previousContacts.sliding + r.previousContacts.rolling) * dt;
      }
      const double stored = testing::normalElasticEnergy(sim.neighbors(), sc.kn()) - stored0;
      ASSERT_GT(P, 0) << "rounds " << rounds << " seed " << seed;
      EXPECT_LT(Dvisc, P) << "rounds " << rounds << " seed " << seed;
      const double imbalance = std::abs(P - Dvisc - Dcont - stored) / P;
      EXPECT_LT(imbalance, 0.12) << "rounds " << rounds << " seed " << seed;
      meanImbalance += imbalance / seeds;
    }
    EXPECT_LT(meanImbalance, 0.04) << "rounds " << rounds;
  }
}

TEST(Implicit, ToleranceFollowsTheStepBeyondOneContactTime) {
  // A solve need be no more accurate than a share of the step's own first-order error: the
  // scene's tolerance up to one contact time, in proportion to the step beyond it, by at most
  // 20x and to at most 2e-2.
  EXPECT_EQ(toleranceOfStep(1e-3, 0.1), 1e-3);
  EXPECT_EQ(toleranceOfStep(1e-3, 1.0), 1e-3);
  EXPECT_DOUBLE_EQ(toleranceOfStep(1e-3, 4.0), 4e-3);
  EXPECT_DOUBLE_EQ(toleranceOfStep(1e-3, 15.0), 1.5e-2);
  EXPECT_DOUBLE_EQ(toleranceOfStep(1e-3, 30.0), 2e-2);
  EXPECT_DOUBLE_EQ(toleranceOfStep(1e-6, 30.0), 2e-5);
  EXPECT_DOUBLE_EQ(toleranceOfStep(1e-2, 3.0), 2e-2);
  // In the step: a step of half a contact time solves to the scene's 1e-3, one of four to
  // 4e-3 (the solves stop at the first iterate below it, so the loosest of 60 steps comes close
  // to it: a contact time taken from k_t, half of k_n, would bound it by 2e-3), and substeps of
  // ~25 contact times stop between 1e-3 and 2e-2.
  auto loosestOf = [](Scene sc) {
    sc.preshear_strain = 0.02;
    Simulation sim(sc);
    sim.finishPreparation();
    double loosest = 0;
    for (int k = 0; k < 60; ++k) {
      sim.advance(1);
      loosest = std::max(loosest, sim.lastImplicitSolve().residual);
    }
    return loosest;
  };
  EXPECT_LE(loosestOf(implicitScene(0.5, 0.5, 1e-4, 300)), 1e-3);
  const double atFour = loosestOf(implicitScene(4.0, 0.5, 1e-4, 300));
  EXPECT_LE(atFour, 4e-3);
  EXPECT_GT(atFour, 2e-3);
  Scene large = implicitScene(30.0, 0.5, 1e-4, 300);
  large.adaptive_dt = true;
  large.adaptive_displacement = 5;
  const double loosest = loosestOf(large);
  EXPECT_GT(loosest, 1e-2);
  EXPECT_LE(loosest, 2e-2);
}

TEST(Implicit, ScenesRecordedWithTheFormerToleranceDefaultStillLoad) {
  // Scenes written out in full before the default tolerance became 1e-3 hold 1e-6, which an
  // explicit scene may not: read back, it is today's default and the hash is the recorded one.
  Scene explicitScene;
  nlohmann::json recorded = sceneToJson(explicitScene);
  recorded.erase("name");
  recorded["implicit_tolerance"] = 1e-6;
  EXPECT_THROW(sceneFromJson(recorded, "recorded"), PresetError);
  const Scene back = recordedSceneFromJson(recorded, "recorded", Scene{}, sceneHash(explicitScene));
  EXPECT_EQ(back.implicit_tolerance, Scene{}.implicit_tolerance);
  EXPECT_EQ(sceneHash(back), sceneHash(explicitScene));
  EXPECT_EQ(recordedSceneFromJson(recorded, "a saved preset", Scene{}).implicit_tolerance,
            Scene{}.implicit_tolerance);
  // An implicit run of that time left it unset (its hash omits it): today's default.
  Scene implicitScene = explicitScene;
  implicitScene.integrator = IntegratorKind::OverdampedImplicit;
  recorded["integrator"] = "overdamped_implicit";
  EXPECT_EQ(recordedSceneFromJson(recorded, "recorded", Scene{}, sceneHash(implicitScene))
                .implicit_tolerance,
            Scene{}.implicit_tolerance);
  // A run that sets 1e-6 today (its hash holds it) keeps it, and so does any other value.
  implicitScene.implicit_tolerance = 1e-6;
  EXPECT_EQ(recordedSceneFromJson(recorded, "recorded", Scene{}, sceneHash(implicitScene))
                .implicit_tolerance,
            1e-6);
  recorded["implicit_tolerance"] = 1e-8;
  EXPECT_EQ(recordedSceneFromJson(recorded, "recorded", Scene{}).implicit_tolerance, 1e-8);
}

// Both solvers, solved tightly (the CG to 3e-12 at dt_factor 3: toleranceOfStep), from the same
// packing over 20 steps.
struct SolverPair {
  Scene scene;
  std::unique_ptr<Simulation> cg, cholesky;
};
SolverPair bothSolversAfterTwentySteps(double mu) {
  SolverPair r{implicitScene(3.0, mu), nullptr, nullptr};
  r.scene.preshear_strain = 0;
  r.scene.implicit_tolerance = 1e-12;
  r.cg = std::make_unique<Simulation>(r.scene);
  Scene chol = r.scene;
  chol.implicit_solver = ImplicitSolver::Cholesky;
  r.cholesky = std::make_unique<Simulation>(chol);
  for (Simulation* sim : {r.cg.get(), r.cholesky.get()}) {
    sim->finishPreparation();
    sim->advance(20);
  }
  return r;
}

TEST(Implicit, CholeskyAndConjugateGradientGiveTheSameStep) {
  const SolverPair r = bothSolversAfterTwentySteps(0.5);
  // The same step up to contacts at the margin of a state switch, which each solver's path
  // through the rounds may decide a step apart: within 0.005 Delta after 20 steps.
  EXPECT_LT(testing::largestSeparation(*r.cg, *r.cholesky), 5e-3 * r.scene.Delta);
  EXPECT_LT(r.cholesky->lastImplicitSolve().residual, 1e-12);
  EXPECT_EQ(r.cholesky->lastImplicitSolve().iterations, 0);
}

TEST(Implicit, CholeskyAndConjugateGradientGiveTheSameStepWithoutFriction) {
  // Frictionless contacts take the operator's two-unknown path.
  const SolverPair r = bothSolversAfterTwentySteps(0.0);
  EXPECT_LT(testing::largestSeparation(*r.cg, *r.cholesky), 5e-3 * r.scene.Delta);
  EXPECT_GT(r.cg->lastImplicitSolve().iterations, 0);
}

TEST(Implicit, ResultsDoNotDependOnTheThreadCount) {
  Scene sc = implicitScene(2.0, 0.5, 0.05, 600);
  sc.preshear_strain = 0.05;
  Simulation one(sc, 1), two(sc, 2);
  one.finishPreparation();
  two.finishPreparation();
  one.advance(300);
  two.advance(300);
  EXPECT_EQ(testing::largestSeparation(one, two), 0.0);
  EXPECT_EQ(one.state().walls.yTop, two.state().walls.yTop);
}

TEST(Implicit, PreparationStepsExplicitlyAtTheDefaultStep) {
  const Scene sc = implicitScene(5.0);
  Simulation sim(sc);
  EXPECT_DOUBLE_EQ(sim.dt(), Scene{}.dt_factor * sc.contactDt() / sc.dt_factor);
  sim.finishPreparation();
  EXPECT_DOUBLE_EQ(sim.dt(), sc.dt());
}

TEST(Implicit, SceneChecksNameTheFields) {
  std::string m = presetErrorOf(R"({"dt_factor": 3})");
  EXPECT_NE(m.find("'dt_factor' (3) must be at most 1"), std::string::npos) << m;
  EXPECT_NE(m.find("overdamped_implicit"), std::string::npos) << m;
  EXPECT_EQ(presetErrorOf(R"({"integrator": "overdamped_implicit", "dt_factor": 3})"), "");
  m = presetErrorOf(R"({"integrator": "overdamped_implicit", "boundary": "lees_edwards"})");
  EXPECT_NE(m.find("'integrator'"), std::string::npos) << m;
  EXPECT_NE(m.find("'boundary'"), std::string::npos) << m;
  m = presetErrorOf(R"({"implicit_solver": "cholesky"})");
  EXPECT_NE(m.find("'implicit_solver'"), std::string::npos) << m;
  m = presetErrorOf(R"({"integrator": "overdamped_implicit", "implicit_tolerance": 0.5})");
  EXPECT_NE(m.find("implicit_tolerance"), std::string::npos) << m;
  m = presetErrorOf(R"({"integrator": "overdamped_implicit", "implicit_rounds": 0})");
  EXPECT_NE(m.find("implicit_rounds"), std::string::npos) << m;
  m = presetErrorOf(R"({"implicit_rounds": 5})");
  EXPECT_NE(m.find("'implicit_rounds'"), std::string::npos) << m;
}

}  // namespace
}  // namespace shearlab
