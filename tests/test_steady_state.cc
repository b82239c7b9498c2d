// Steady-state analysis on synthetic series with known answers: the transient is detected
// where it ends, and block error bars match the true standard error of the mean.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.h"
#include "engine/analysis/steady_state.h"

namespace shearlab {
namespace {

double gaussian(Rng& rng) {  // Box-Muller
  const double u = std::max(rng.uniform(), 1e-300), v = rng.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}

std::vector<Sample> series(double strain, double every, double tau, double noise, uint64_t seed) {
  Rng rng(seed);
  std::vector<Sample> out;
  for (double t = every; t <= strain + 1e-9; t += every) {
    Sample s;
    s.strain = t;
    const double relax = std::exp(-t / tau);
    s.H = 40 + 5 * relax + noise * gaussian(rng);
    s.mu = 0.4 + 0.3 * relax + 0.01 * noise * gaussian(rng);
    s.P_ext = 1.0, s.D_visc = 0.5, s.D_slid = 0.45, s.D_roll = 0.05;
    out.push_back(s);
  }
  return out;
}

TEST(SteadyState, DetectsTheEndOfAnExponentialTransient) {
  // H relaxes by 5 with tau = 1 strain over noise 0.05: the transient lasts a few tau.
  const auto s = series(40, 0.05, 1.0, 0.05, 1);
  const double start = detectTransientEnd(s, 2.0);
  EXPECT_GE(start, 3.0) << "accepted while H was still relaxing";
  EXPECT_LE(start, 12.0) << "kept discarding long after the transient";
}

TEST(SteadyState, NoTransientMeansTheWindowStartsAtZero) {
  const auto s = series(20, 0.05, 1e-6, 0.05, 2);
  EXPECT_EQ(detectTransientEnd(s, 2.0), 0.0);
}

TEST(SteadyState, ReportsNotReachedWhenTheRunIsAllTransient) {
  const auto s = series(6, 0.05, 50.0, 0.001, 3);  // slow drift, tiny noise
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_FALSE(st.reached);
  EXPECT_NEAR(st.startStrain, 3.0, 1e-9) << "falls back to the second half";
}

TEST(SteadyState, BlockErrorsMatchTheStandardErrorOfIndependentNoise) {
  // Many independent runs of white noise: the reported errors should match the scatter of the
  // means (ratio within 25%), and the means should be unbiased.
  double sumMean = 0, sumMean2 = 0, sumErr2 = 0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    const auto s = series(20, 0.05, 1e-6, 0.2, 100 + r);
    const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
    const Estimate e = st.values.at("H");
    sumMean += e.mean, sumMean2 += e.mean * e.mean, sumErr2 += e.error * e.error;
  }
  const double mean = sumMean / runs;
  const double scatter = std::sqrt(sumMean2 / runs - mean * mean);
  const double reported = std::sqrt(sumErr2 / runs);
  EXPECT_NEAR(mean, 40.0, 4 * scatter / std::sqrt(runs));
  EXPECT_NEAR(reported / scatter, 1.0, 0.25);
}

TEST(SteadyState, EnergyResidualUsesTheSteadyWindow) {
  const auto s = series(10, 0.05, 1e-6, 0.0, 4);
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_NEAR(st.energyResidual, 0.0, 1e-12);  // 1 - 0.5 - 0.45 - 0.05
}

TEST(SteadyState, RmsObservablesAverageTheirSquares) {
  std::vector<Sample> s;
  for (int k = 1; k <= 100; ++k) {
    Sample x;
    x.strain = 0.1 * k;
    x.L = k % 2 ? 1.0 : 3.0;  // rms over time is sqrt(5), the mean would be 2
    x.H = 40, x.mu = 0.4, x.P_ext = 1;
    s.push_back(x);
  }
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_NEAR(st.values.at("L").mean, std::sqrt(5.0), 1e-12);
}

TEST(SteadyState, SlowDriftIsReportedNotHidden) {
  // H grows by 0.05 per strain under noise 0.2: successive 2-strain blocks agree within 2 sigma
  // (so the window starts early), but the trend over the window is flagged.
  Rng rng(7);
  std::vector<Sample> s;
  for (int k = 1; k <= 800; ++k) {
    Sample x;
    x.strain = 0.05 * k;
    x.H = 40 + 0.05 * x.strain + 0.2 * gaussian(rng);
    x.mu = 0.4 + 0.01 * gaussian(rng);
    x.P_ext = 1;
    s.push_back(x);
  }
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  ASSERT_TRUE(st.drift.count("H"));
  EXPECT_NEAR(st.drift.at("H").mean, 0.05, 4 * st.drift.at("H").error);
  ASSERT_FALSE(st.driftWarnings.empty());
  EXPECT_NE(st.driftWarnings.front().find("H still drifts"), std::string::npos);
  // Without the trend nothing is flagged.
  for (auto& x : s) x.H -= 0.05 * x.strain;
  EXPECT_TRUE(analyseSteadyState(s, 2.0, 1.0).driftWarnings.empty());
}

}  // namespace
}  // namespace shearlab
