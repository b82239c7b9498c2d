// The shear step: the contact step dt_factor eta0 c_d / k_n, capped at large J so that the
// affine displacement per step between neighbours one D apart stays below max_affine_step
// overlap scales (gamma_dot dt <= max_affine_step Delta). Preparation keeps the contact step.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/io/preset.h"
#include "engine/scene/scene_schema.h"
#include "test_support.h"

namespace shearlab {
namespace {

TEST(TimeStep, ContactStepBelowTheCapAffineCapAbove) {
  Scene s;
  // Where the two bounds meet: J dt_factor c_d = max_affine_step (J ~ 0.127 by default).
  const double crossover = s.max_affine_step / (s.dt_factor * kDragCoefficient);
  EXPECT_GT(crossover, 0.1) << "the study's J range keeps its contact step";
  for (const double J : {1e-6, 1e-4, 1e-2, 0.1, 0.99 * crossover}) {
    s.J = J;
    EXPECT_DOUBLE_EQ(s.dt(), s.contactDt()) << "J = " << J;
  }
  for (const double J : {1.01 * crossover, 0.25, 1.0, 10.0}) {
    s.J = J;
    EXPECT_LT(s.dt(), s.contactDt()) << "J = " << J;
    EXPECT_NEAR(s.gammaDot() * s.dt(), s.max_affine_step * s.Delta, 1e-12 * s.Delta) << "J = " << J;
  }
  // The cap follows its field and Delta; the steps per strain follow the step.
  s.J = 1.0;
  s.max_affine_step = 0.25;
  s.Delta = 1e-4;
  EXPECT_NEAR(s.gammaDot() * s.dt(), 0.25e-4, 1e-16);
  EXPECT_EQ(s.stepsPerStrain(), 40000);
}

TEST(TimeStep, PreparationKeepsTheContactStepAndShearTakesTheCappedOne) {
  Scene sc = testing::quickScene(150, 0.5, 1.0, 1.0);
  sc.initial_phi = 0.5;
  sc.Delta = 1e-4;
  Simulation sim(sc);
  ASSERT_FALSE(sim.shearing());
  EXPECT_DOUBLE_EQ(sim.dt(), sc.contactDt());
  const double t0 = sim.state().time;
  sim.step();
  EXPECT_NEAR(sim.state().time - t0, sc.contactDt(), 1e-15) << "a preparation step";
  sim.finishPreparation();
  ASSERT_TRUE(sim.shearing());
  EXPECT_DOUBLE_EQ(sim.dt(), sc.dt());
  EXPECT_LT(sim.dt(), 0.2 * sc.contactDt()) << "at J = 1 the cap binds: ~8x below";
  // One step shears the box by exactly the capped strain.
  const double strain0 = sim.state().strain;
  sim.step();
  EXPECT_NEAR(sim.state().strain - strain0, sc.max_affine_step * sc.Delta, 1e-15);
}

// A scene whose step the cap changed gets a hash of its own (a run made before the cap is not
// resumed with another step); below the crossover the default leaves the hash alone.
TEST(TimeStep, TheCapCountsInTheSceneHashWhereItBinds) {
  const FieldSpec* cap = findField("max_affine_step");
  ASSERT_NE(cap, nullptr);
  ASSERT_TRUE(cap->alsoHashedWhen);
  Scene slow = testing::quickScene(150, 0.5, 0.05, 1.0), fast = slow;
  fast.J = 1.0;
  EXPECT_FALSE(cap->alsoHashedWhen(slow));
  EXPECT_TRUE(cap->alsoHashedWhen(fast));
  // Below the crossover a lifted cap changes nothing but is a setting, so it is hashed.
  Scene lifted = slow;
  lifted.max_affine_step = 100;
  EXPECT_DOUBLE_EQ(lifted.dt(), slow.dt());
  EXPECT_NE(sceneHash(lifted), sceneHash(slow));
  // Above it, the default and a lifted cap are different steps and different hashes.
  Scene fastLifted = fast;
  fastLifted.max_affine_step = 100;
  EXPECT_NE(sceneHash(fastLifted), sceneHash(fast));
}

TEST(TimeStep, ALiveEditAcrossTheCapKeepsSamplesAtTheirStrains) {
  Scene sc = testing::quickScene(150, 0.5, 0.05, 3.0);
  sc.sample_every = 0.05;
  Simulation sim(sc);
  sim.finishPreparation();
  while (sim.samples().size() < 4) sim.advance(1);
  Scene faster = sim.scene();
  faster.J = 0.5;  // past the cap: a step ~4x below the contact step
  sim.changeParameters(faster);
  Scene uncapped = faster;
  uncapped.max_affine_step = 100;
  ASSERT_GT(faster.stepsPerSample(), 3 * uncapped.stepsPerSample()) << "the cap binds";
  const size_t before = sim.samples().size();
  while (sim.samples().size() < before + 4) sim.advance(1);
  const auto& samples = sim.samples();
  for (size_t k = before; k < samples.size(); ++k)
    EXPECT_NEAR(samples[k].strain - samples[k - 1].strain, 0.05, faster.gammaDot() * faster.dt())
        << "sample " << k;
}

}  // namespace
}  // namespace shearlab
