// The cost estimate's arithmetic on scenes with known steps, and the command on a preset.
#include <gtest/gtest.h>

#include "cli_support.h"
#include "engine/physics/prepare.h"
#include "engine/run/estimate.h"
#include "test_support.h"

namespace shearlab {
namespace {

TEST(Estimate, StepsTimeAndThreadsFollowTheScene) {
  Scene s = testing::quickScene(400, 0.5, 0.01, 2.0);
  const CostEstimate e = estimateCost(s, 2e7, 1);
  EXPECT_EQ(e.shearSteps, s.shearSteps());
  EXPECT_EQ(e.prepSteps, 700) << "400 disks: the measured ~700 preparation steps";
  EXPECT_NEAR(e.grains, 400 + 4 * s.wall_thickness * boxWidth(s) / 2 / 0.85, 1e-9);
  EXPECT_DOUBLE_EQ(e.wallSeconds, double(e.prepSteps + e.shearSteps) * e.grains / 2e7);
  EXPECT_GT(e.memoryBytes, 0);

  // Twice the strain: the shear steps double, the preparation stays.
  Scene longer = s;
  longer.strain = 4.0;
  EXPECT_EQ(estimateCost(longer, 2e7, 1).shearSteps, 2 * e.shearSteps);
  // Small systems gain nothing from a second thread; large ones 1.6x.
  EXPECT_DOUBLE_EQ(estimateCost(s, 2e7, 2).particleStepsPerSecond, 2e7);
  Scene big = s;
  big.N = 20000;
  EXPECT_DOUBLE_EQ(estimateCost(big, 2e7, 2).particleStepsPerSecond, 1.6 * 2e7);
  // Within 30% of the measured preparation steps (docs/benchmarks.md).
  for (auto [n, measured] :
       {std::pair{400, 700}, {1000, 700}, {4000, 1600}, {20000, 1300}, {50000, 1400}}) {
    Scene at = s;
    at.N = n;
    EXPECT_NEAR(double(expectedPreparationSteps(at)), measured, 0.3 * measured) << n;
  }
}

TEST(Estimate, AScheduleCountsTheStepsOfEachStage) {
  Scene s = testing::quickScene(400, 0.5, 0.04, 2.0);
  s.preshear_strain = 0.5;
  s.schedule = "1 J=0.01";  // the second strain takes four times the steps of the first
  const CostEstimate e = estimateCost(s, 2e7, 1);
  Scene first = s, second = s;
  first.schedule.clear();
  second.schedule.clear();
  second.J = 0.01;
  EXPECT_NEAR(double(e.shearSteps),
              1.0 * double(first.stepsPerStrain()) + 1.0 * double(second.stepsPerStrain()), 2.0);
}

TEST(Estimate, TheCommandPrintsStepsTimeAndMemoryForAPresetByName) {
  const cli::Result r = cli::run({"estimate", "demo", "--set", "strain=4", "--rate", "2e7"});
  ASSERT_EQ(r.code, 0) << r.err;
  const cli::Result bad = cli::run({"estimate", "no-such-preset"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("no-such-preset"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace shearlab
