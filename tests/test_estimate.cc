// The cost estimate's arithmetic on scenes with known steps, and the command on a preset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.h"
#include "engine/io/preset.h"
#include "engine/physics/prepare.h"
#include "engine/run/estimate.h"
#include "engine/run/faster_route.h"
#include "engine/run/systematics.h"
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
  Scene bulk = s;
  bulk.boundary = BoundaryKind::LeesEdwards;
  EXPECT_EQ(estimateCost(bulk, 2e7, 1).grains, 400.0) << "a Lees-Edwards box has no wall grains";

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

TEST(Estimate, RateClassesSeparateTheKindsOfStep) {
  // A sweep calibrates once per class: fixed explicit steps share a rate across J, N and dt,
  // but not across friction or integrators; each implicit or adaptive scene has its own.
  Scene a;
  a.mu_p = 0.5;
  Scene b = a;
  b.J = 1e-4, b.N = 4000, b.dt_factor = 0.05;
  EXPECT_EQ(rateClass(a), rateClass(b));
  Scene frictionless = a;
  frictionless.mu_p = 0;
  EXPECT_NE(rateClass(a), rateClass(frictionless));
  Scene implicitA = a;
  implicitA.integrator = IntegratorKind::OverdampedImplicit;
  implicitA.dt_factor = 10;
  Scene implicitB = implicitA;
  implicitB.dt_factor = 30;
  EXPECT_NE(rateClass(implicitA), rateClass(a));
  EXPECT_NE(rateClass(implicitA), rateClass(implicitB));
  Scene adaptive = a;
  adaptive.adaptive_dt = true;
  EXPECT_NE(rateClass(adaptive), rateClass(a));
  Scene otherSeed = implicitA;  // what a sweep varies beside the physics
  otherSeed.seed = 7, otherSeed.strain = 3;
  EXPECT_EQ(rateClass(otherSeed), rateClass(implicitA));
  Scene inertial = a;
  inertial.integrator = IntegratorKind::Inertial;
  EXPECT_NE(rateClass(inertial), rateClass(a));
  Scene box = a;
  box.boundary = BoundaryKind::LeesEdwards;
  EXPECT_NE(rateClass(box), rateClass(a));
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

// The flags a user is told to add give the very scene that was priced.
std::vector<std::string> assignmentsOf(const std::string& flags) {
  std::vector<std::string> out;
  std::istringstream words(flags);
  for (std::string flag, value; words >> flag >> value;) {
    EXPECT_EQ(flag, "--set") << flags;
    out.push_back(value);
  }
  return out;
}

TEST(Estimate, AFasterRouteIsNamedWhereTheMapMeasuredOne) {
  const Scene s = testing::quickScene(400, 0.5, 1e-4, 8.0);
  const auto route = fasterRoute(s);
  ASSERT_TRUE(route);
  const Scene& r = route->scene;
  EXPECT_TRUE(r.implicit());
  EXPECT_TRUE(r.adaptive_dt);
  EXPECT_EQ(r.dt_factor, 30.0);
  EXPECT_EQ(r.adaptive_displacement, 5.0);
  Scene told = s;
  applyOverrides(told, assignmentsOf(setFlags(route->assignments)));
  EXPECT_EQ(sceneHash(told), sceneHash(r));
  // The same physics otherwise: only the step changed, 300 times longer.
  Scene back = r;
  back.integrator = s.integrator, back.adaptive_dt = s.adaptive_dt;
  back.dt_factor = s.dt_factor, back.adaptive_displacement = s.adaptive_displacement;
  EXPECT_EQ(sceneHash(back), sceneHash(s));
  EXPECT_NEAR(r.dt() / s.dt(), 30.0 / s.dt_factor, 1e-12 * 300);
  // What the map measured at the nearer of its two J.
  for (auto [J, at] :
       {std::pair{1e-4, "J = 1e-4"}, {3e-4, "J = 1e-4"}, {5e-4, "J = 1e-3"}, {1e-3, "J = 1e-3"}}) {
    Scene atJ = s;
    atJ.J = J;
    const auto named = fasterRoute(atJ);
    ASSERT_TRUE(named) << J;
    EXPECT_NE(named->measured.find(at), std::string::npos) << J << ": " << named->measured;
    EXPECT_EQ(named->measured.find("not measured below"), std::string::npos) << J;
  }
  Scene lower = s;  // beyond the map: named, with that said
  lower.J = 1e-5;
  const auto beyond = fasterRoute(lower);
  ASSERT_TRUE(beyond);
  EXPECT_NE(beyond->measured.find("not measured below J = 1e-4"), std::string::npos);
  Scene coarser = s;
  coarser.dt_factor = 0.2;
  EXPECT_TRUE(fasterRoute(coarser)) << "a coarser explicit step than the map's reference";
}

TEST(Estimate, NoFasterRouteWhereTheMapMeasuredNone) {
  const Scene s = testing::quickScene(400, 0.5, 1e-4, 8.0);
  Scene fast = s;
  fast.J = 1.1e-3;  // above the J = 1e-3 map, where the gain falls to 1.5-1.8x at 1e-2
  Scene implicitStep = s;
  applyOverrides(implicitStep, {"integrator=overdamped_implicit"});
  Scene inertial = s;
  applyOverrides(inertial, {"integrator=inertial"});
  Scene adaptive = s;
  applyOverrides(adaptive, {"adaptive_dt=true"});
  Scene box = s;
  applyOverrides(box, {"boundary=lees_edwards"});
  Scene scheduled = s;
  scheduled.schedule = "4 J=0.01";
  Scene fine = s;  // the map compared the route with the default dt_factor 0.1
  fine.dt_factor = 0.05;
  for (const Scene& none : {fast, implicitStep, inertial, adaptive, box, scheduled, fine})
    EXPECT_FALSE(fasterRoute(none)) << sceneToJson(none).dump();
}

TEST(Estimate, TheCommandNamesTheFasterRouteAtLowJ) {
  const cli::Output low =
      cli::runCapturing({"estimate", "demo", "--set", "J=1e-4", "--rate", "2e7"});
  ASSERT_EQ(low.code, 0) << low.err;
  EXPECT_NE(low.out.find("faster: --set integrator=overdamped_implicit --set adaptive_dt=true"),
            std::string::npos)
      << low.out;
  EXPECT_NE(low.out.find("the route, measured at J = 1e-4"), std::string::npos) << low.out;
  // A given rate is the explicit step's: the route is named, not priced with it.
  EXPECT_EQ(low.out.find("less here"), std::string::npos) << low.out;
  // Priced on a rate of its own, measured here: the route is cheaper than the scene's step.
  const cli::Output priced = cli::runCapturing({"estimate", "demo", "--set", "J=1e-4"});
  ASSERT_EQ(priced.code, 0) << priced.err;
  const size_t less = priced.out.find("x less here)");
  ASSERT_NE(less, std::string::npos) << priced.out;
  const size_t open = priced.out.rfind('(', less);
  EXPECT_GT(std::stod(priced.out.substr(open + 1, less - open - 1)), 1.0) << priced.out;
  const cli::Output high =
      cli::runCapturing({"estimate", "demo", "--set", "J=1e-2", "--rate", "2e7"});
  ASSERT_EQ(high.code, 0) << high.err;
  EXPECT_EQ(high.out.find("faster:"), std::string::npos) << high.out;
}

TEST(Estimate, ALongExplicitRunAtLowJNamesTheFasterRouteBeforeItStarts) {
  const std::string dir = cli::scratchDir("long_low_j"), err = dir + "/stderr.txt";
  const pid_t pid =
      cli::start({"run", "demo", "--set", "J=1e-4", "--out", dir + "/run", "--threads", "1"}, err);
  const bool named = cli::waitFor(
      [&] { return cli::slurp(err).find("shearlab: the route,") != std::string::npos; }, 60);
  kill(pid, SIGTERM);  // the notice comes before any work: no need to wait for the run
  const int code = cli::wait(pid);
  const std::string text = cli::slurp(err);
  ASSERT_TRUE(named) << text;
  EXPECT_EQ(code, 143) << "a stop by SIGTERM, as at any time of a run: " << text;
  EXPECT_NE(text.find("shearlab: estimate:"), std::string::npos) << text;
  EXPECT_NE(text.find("shearlab: faster: --set integrator=overdamped_implicit"), std::string::npos)
      << text;
}

TEST(Estimate, SystematicsInterpolateTheAccuracyMap) {
  const auto& delta = accuracyMaps()[0].delta;
  // At a measured setting, the measured difference; at the reference or finer, none.
  const Offset at = offsetFromMap(delta, 1e-3);
  EXPECT_TRUE(at.inMap);
  EXPECT_DOUBLE_EQ(at.phi, delta[2].phi - delta[0].phi);
  EXPECT_DOUBLE_EQ(offsetFromMap(delta, 1e-5).phi, 0.0);
  // Between two, log-linearly: halfway in log(Delta), halfway in phi.
  const double mid = std::sqrt(3e-4 * 1e-3);
  EXPECT_NEAR(offsetFromMap(delta, mid).phi, 0.5 * (delta[1].phi + delta[2].phi) - delta[0].phi,
              1e-12);
  EXPECT_FALSE(offsetFromMap(delta, 0.05).inMap);
  // N runs the other way: fewer disks move away from the 4,000-disk reference.
  const auto& n = accuracyMaps()[0].n;
  EXPECT_DOUBLE_EQ(offsetFromMap(n, 8000).phi, 0.0);
  EXPECT_GT(offsetFromMap(n, 500).phi, 0.0);
  EXPECT_FALSE(offsetFromMap(n, 100).inMap);
}

TEST(Estimate, SystematicsLineNamesEachKnobsOffset) {
  Scene sc;  // Delta 1e-3, dt_factor 0.1
  sc.N = 400;
  const std::string m = describeSystematics(sc);
  EXPECT_NE(m.find("Delta 0.001: phi +0.0061, mu +0.027 against Delta = 1e-4"), std::string::npos)
      << m;
  EXPECT_NE(m.find("N 400: phi +0.0044"), std::string::npos) << m;
  // The three-seed row's phi at 0.1 against its 0.05 reference, to the printed digits.
  const auto& dt = accuracyMaps()[0].dtFactor;
  char expected[64];
  std::snprintf(expected, sizeof expected, "dt_factor 0.1: phi %+.4f", dt[1].phi - dt[0].phi);
  EXPECT_NE(m.find(expected), std::string::npos) << m;
  // Between two settings, log-linearly (0.15 is not a grid point).
  const double t = std::log(0.15 / 0.1) / std::log(0.2 / 0.1);
  std::snprintf(expected, sizeof expected, "dt_factor 0.15: phi %+.4f",
                dt[1].phi + t * (dt[2].phi - dt[1].phi) - dt[0].phi);
  Scene between = sc;
  between.dt_factor = 0.15;
  EXPECT_NE(describeSystematics(between).find(expected), std::string::npos);
  Scene inertial = sc;  // the maps are of the overdamped step
  inertial.integrator = IntegratorKind::Inertial;
  EXPECT_NE(describeSystematics(inertial).find("dt_factor 0.1 (inertial): not in the map"),
            std::string::npos);
  sc.Delta = 0.05;
  sc.dt_factor = 0.5;
  EXPECT_NE(describeSystematics(sc).find("Delta 0.05: beyond the map"), std::string::npos);
  EXPECT_NE(describeSystematics(sc).find("dt_factor 0.5: beyond the map"), std::string::npos);
}

TEST(Estimate, FrictionlessScenesReadTheFrictionlessMapWithItsTimeStepRow) {
  Scene sc;  // Delta 1e-3, dt_factor 0.1, N 1,000
  sc.mu_p = 0;
  const AccuracyMap& map = accuracyMapFor(sc);
  EXPECT_EQ(&map, &accuracyMaps()[1]);
  const std::string m = describeSystematics(sc);
  EXPECT_NE(m.find("(mu_p 0, J 1e-2"), std::string::npos) << m;
  // The row's measured phi at 0.1 against its 0.05 reference, to the printed digits.
  char expected[64];
  std::snprintf(expected, sizeof expected, "dt_factor 0.1: phi %+.4f",
                map.dtFactor[1].phi - map.dtFactor[0].phi);
  EXPECT_NE(m.find(expected), std::string::npos) << m;
  EXPECT_NE(m.find("N 1000: no trend resolved"), std::string::npos) << m;
  sc.dt_factor = 0.02;  // finer than the row's reference: not measured, so no offset claimed
  EXPECT_NE(describeSystematics(sc).find("dt_factor 0.02: beyond the map"), std::string::npos);
  sc.dt_factor = 0.1;
  sc.mu_p = 0.01;  // any friction: the frictional map and its own (three-seed) row
  const auto& frictional = accuracyMaps()[0].dtFactor;
  std::snprintf(expected, sizeof expected, "dt_factor 0.1: phi %+.4f",
                frictional[1].phi - frictional[0].phi);
  EXPECT_NE(describeSystematics(sc).find(expected), std::string::npos);
}

TEST(Estimate, SystematicsTablesAreTheAccuracyMapsJson) {
  // The tables in engine/run/systematics.cc must be the ones docs/accuracy.md shows.
  for (const AccuracyMap& map : accuracyMaps()) {
    std::ifstream in(std::string(SHEARLAB_SOURCE_DIR) + "/" + map.json);
    ASSERT_TRUE(in) << map.json;
    const nlohmann::json json = nlohmann::json::parse(in);
    auto check = [&](const char* knob, const std::vector<MapPoint>& table) {
      ASSERT_EQ(json.at(knob).size(), table.size()) << map.json << " " << knob;
      for (const MapPoint& point : table) {
        bool found = false;
        for (const auto& row : json.at(knob))
          if (std::stod(row.at("setting").get<std::string>()) == point.setting) {
            found = true;
            EXPECT_DOUBLE_EQ(row.at("mu").at("mean").get<double>(), point.mu) << knob;
            EXPECT_DOUBLE_EQ(row.at("phi").at("mean").get<double>(), point.phi) << knob;
          }
        EXPECT_TRUE(found) << map.json << " " << knob << " " << point.setting;
      }
    };
    check("Delta", map.delta);
    if (!map.n.empty()) check("N", map.n);
    if (!map.dtFactor.empty()) check("dt_factor", map.dtFactor);
  }
}

}  // namespace
}  // namespace shearlab
