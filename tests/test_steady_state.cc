// Steady-state analysis on synthetic series with known answers: the transient is detected
// where it ends, block error bars match the true standard error of the mean, a window is a
// state point only without drift and in force balance, ratios are ratios of means, and the
// estimate of further strain matches a known relaxation.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/steady_state.h"
#include "engine/io/summary.h"
#include "engine/physics/rng.h"
#include "sanitizer_build.h"

namespace shearlab {
namespace {

double gaussian(Rng& rng) {  // Box-Muller
  const double u = std::max(rng.uniform(), 1e-300), v = rng.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}

// Walls in balance with unit pressure; mu is the per-sample ratio sigma / p.
void setStresses(Sample& s, double mu, double p = 1.0) {
  s.p = s.p_bottom = p;
  s.sigma = s.sigma_bottom = mu * p;
  s.mu = mu;
}

std::vector<Sample> series(double strain, double every, double tau, double noise, uint64_t seed) {
  Rng rng(seed);
  std::vector<Sample> out;
  for (double t = every; t <= strain + 1e-9; t += every) {
    Sample s;
    s.strain = t;
    const double relax = std::exp(-t / tau);
    s.H = 40 + 5 * relax + noise * gaussian(rng);
    setStresses(s, 0.4 + 0.3 * relax + 0.01 * noise * gaussian(rng));
    s.P_ext = 1.0, s.D_visc = 0.5, s.D_slid = 0.45, s.D_roll = 0.05;
    out.push_back(s);
  }
  return out;
}

// A noisy sheared state: H, mu, p and both walls stationary; phi(t) is given. Sample every 0.05.
template <class Phi>
std::vector<Sample> noisyState(double strain, Phi phi, uint64_t seed) {
  Rng rng(seed);
  std::vector<Sample> out;
  const int n = static_cast<int>(std::lround(strain / 0.05));
  for (int k = 1; k <= n; ++k) {
    Sample s;
    s.strain = 0.05 * k;
    s.H = 40 + 0.05 * gaussian(rng);
    s.phi = phi(s.strain) + 0.002 * gaussian(rng);
    s.p = 1 + 0.02 * gaussian(rng);
    s.p_bottom = s.p + 0.005 * gaussian(rng);
    s.sigma = 0.4 + 0.01 * gaussian(rng);
    s.sigma_bottom = s.sigma + 0.003 * gaussian(rng);
    s.mu = s.sigma / s.p;
    s.P_ext = 1.0, s.D_visc = 0.5, s.D_slid = 0.45, s.D_roll = 0.05;
    out.push_back(s);
  }
  return out;
}

bool anyContains(const std::vector<std::string>& lines, const std::string& what) {
  for (const auto& l : lines)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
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
  EXPECT_FALSE(st.reasons.empty());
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
  EXPECT_TRUE(st.reached) << joined(st.reasons);
  EXPECT_NEAR(st.energyResidual, 0.0, 1e-12);  // 1 - 0.5 - 0.45 - 0.05
}

TEST(SteadyState, RmsObservablesAverageTheirSquares) {
  std::vector<Sample> s;
  for (int k = 1; k <= 100; ++k) {
    Sample x;
    x.strain = 0.1 * k;
    x.L = k % 2 ? 1.0 : 3.0;  // rms over time is sqrt(5), the mean would be 2
    x.H = 40, x.P_ext = 1;
    setStresses(x, 0.4);
    s.push_back(x);
  }
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_NEAR(st.values.at("L").mean, std::sqrt(5.0), 1e-12);
}

TEST(SteadyState, SlowDriftIsReportedNotHidden) {
  // H grows by 0.05 per strain under noise 0.2: successive 2-strain blocks agree within 2 sigma,
  // so the block test alone would accept the run from the start; the drift refuses it.
  Rng rng(7);
  std::vector<Sample> s;
  for (int k = 1; k <= 800; ++k) {
    Sample x;
    x.strain = 0.05 * k;
    x.H = 40 + 0.05 * x.strain + 0.2 * gaussian(rng);
    setStresses(x, 0.4 + 0.01 * gaussian(rng));
    x.P_ext = 1;
    s.push_back(x);
  }
  EXPECT_GE(detectTransientEnd(s, 2.0), 0.0);
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_FALSE(st.reached);
  ASSERT_TRUE(st.drift.count("H"));
  EXPECT_NEAR(st.drift.at("H").perStrain, 0.05, 4 * st.drift.at("H").error);
  EXPECT_TRUE(st.drift.at("H").significant);
  EXPECT_TRUE(anyContains(st.reasons, "H drifts by")) << joined(st.reasons);
  // Without the trend the run is a state point from the start.
  for (auto& x : s) x.H -= 0.05 * x.strain;
  const SteadyState flat = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_TRUE(flat.reached) << joined(flat.reasons);
  EXPECT_TRUE(flat.reasons.empty());
}

TEST(SteadyState, DriftingPhiIsRefusedWithTheDriftNamed) {
  // phi creeps up by 0.002 per strain (slow dilation under drag) while H and mu are stationary:
  // the block test passes at once, the drift test refuses every window.
  const auto s = noisyState(
      20, [](double t) { return 0.80 + 0.002 * t; }, 11);
  EXPECT_EQ(detectTransientEnd(s, 2.0), 0.0);
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_FALSE(st.reached);
  EXPECT_NEAR(st.startStrain, 10.0, 1e-9);
  ASSERT_TRUE(st.drift.count("phi"));
  EXPECT_TRUE(st.drift.at("phi").significant);
  EXPECT_NEAR(st.drift.at("phi").perStrain, 0.002, 4 * st.drift.at("phi").error);
  EXPECT_NEAR(st.drift.at("phi").change, 0.02, 0.004);
  EXPECT_TRUE(anyContains(st.reasons, "phi drifts by")) << joined(st.reasons);
  EXPECT_TRUE(anyContains(st.reasons, "over the 10-strain window")) << joined(st.reasons);
  EXPECT_FALSE(anyContains(st.reasons, "H drifts")) << joined(st.reasons);
  EXPECT_FALSE(anyContains(st.reasons, "force balance")) << joined(st.reasons);
  EXPECT_TRUE(std::isfinite(st.moreStrain));
  EXPECT_GT(st.moreStrain, 0.0);
  EXPECT_EQ(st.moreStrainQuantity, "phi");
}

TEST(SteadyState, StationaryNoisySeriesIsAStatePoint) {
  const auto s = noisyState(
      20, [](double) { return 0.80; }, 12);
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_TRUE(st.reached) << joined(st.reasons);
  EXPECT_TRUE(st.reasons.empty());
  EXPECT_LE(st.startStrain, 4.0);
  EXPECT_GE(st.blocks, 4u);
  EXPECT_TRUE(std::isnan(st.moreStrain));
  EXPECT_TRUE(st.pressure.evaluated && st.pressure.balanced);
  EXPECT_TRUE(st.shear.evaluated && st.shear.balanced);
  EXPECT_NEAR(st.values.at("phi").mean, 0.80, 4 * st.values.at("phi").error);
  for (const char* name : {"H", "phi", "mu", "p_bottom"}) {
    ASSERT_TRUE(st.drift.count(name)) << name;
    EXPECT_FALSE(st.drift.at(name).significant) << name;
  }
}

TEST(SteadyState, RatiosAreRatiosOfMeansNotMeansOfRatios) {
  // p fluctuates by +-40% while sigma = mu0 p: mu is mu0 either way, but J = gamma_dot / p per
  // sample is biased high on average (<1/p> > 1/<p>); the reported J is gamma_dot / <p>.
  // Dissipations split sigma gamma_dot Omega between viscous, sliding and rolling at random, so
  // the power identity mu = Dt_visc + Dt_cont must hold exactly for ratios of means.
  const double mu0 = 0.37, rate = 0.01, Omega = 1600;
  Rng rng(21);
  std::vector<Sample> s;
  for (int k = 1; k <= 400; ++k) {
    Sample x;
    x.strain = 0.05 * k;
    x.H = 40, x.phi = 0.8;
    x.p = x.p_bottom = rng.uniform(0.6, 1.4);
    x.sigma = x.sigma_bottom = mu0 * x.p;
    x.mu = x.sigma / x.p;
    x.gamma_dot = rate, x.Omega = Omega;
    x.J = rate / x.p;
    const double power = x.sigma * rate * Omega, visc = rng.uniform(0.2, 0.6),
                 slid = rng.uniform(0.5, 1.0) * (1 - visc);
    x.P_ext = power;
    x.D_visc = visc * power, x.D_slid = slid * power, x.D_roll = power - x.D_visc - x.D_slid;
    s.push_back(x);
  }
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  const auto& v = st.values;
  EXPECT_NEAR(v.at("mu").mean, mu0, 1e-9);
  EXPECT_NEAR(v.at("mu_bottom").mean, mu0, 1e-9);
  EXPECT_DOUBLE_EQ(v.at("J").mean, rate / v.at("p").mean);
  double perSampleJ = 0, p = 0;
  size_t n = 0;
  for (const auto& x : s)
    if (x.strain > st.startStrain + 1e-9) perSampleJ += x.J, p += x.p, ++n;
  perSampleJ /= n, p /= n;
  EXPECT_NEAR(v.at("J").mean, rate / p, 1e-12 * rate);  // equal blocks: <p> of the window
  EXPECT_GT(perSampleJ, 1.04 * v.at("J").mean) << "the mean of ratios should be biased high";
  EXPECT_NEAR(v.at("Dt_visc").mean + v.at("Dt_cont").mean, v.at("mu").mean, 1e-9);
  EXPECT_NEAR(v.at("Dt_slid").mean + v.at("Dt_roll").mean, v.at("Dt_cont").mean, 1e-12);

  // sigma constant instead: the mean of per-sample mu is biased, <sigma> / <p> is reported.
  for (auto& x : s) x.sigma = x.sigma_bottom = 0.4, x.mu = x.sigma / x.p;
  const SteadyState c = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_NEAR(c.values.at("mu").mean, c.values.at("sigma").mean / c.values.at("p").mean, 1e-12);
  double perSampleMu = 0;
  n = 0;
  for (const auto& x : s)
    if (x.strain > c.startStrain + 1e-9) perSampleMu += x.mu, ++n;
  EXPECT_GT(perSampleMu / n, 1.04 * c.values.at("mu").mean);
  EXPECT_LT(c.values.at("mu").error, 0.02);
}

TEST(SteadyState, WallPressureImbalanceIsNotAStatePoint) {
  auto s = noisyState(
      20, [](double) { return 0.80; }, 13);
  Rng rng(14);
  for (auto& x : s) x.p_bottom = x.p + 0.3 + 0.01 * gaussian(rng);
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_FALSE(st.reached);
  ASSERT_TRUE(st.pressure.evaluated);
  EXPECT_FALSE(st.pressure.balanced);
  EXPECT_NEAR(st.pressure.difference.mean, 0.3, 0.01);
  EXPECT_TRUE(st.shear.balanced);
  EXPECT_TRUE(anyContains(st.reasons, "bottom wall pressure 1.3")) << joined(st.reasons);
  EXPECT_TRUE(anyContains(st.reasons, "not in force balance")) << joined(st.reasons);
  EXPECT_FALSE(anyContains(st.reasons, "shear stress")) << joined(st.reasons);
  EXPECT_TRUE(std::isfinite(st.moreStrain));
  // A 0.5% systematic is within the 1% floor even where the errors are far smaller.
  for (auto& x : s) x.p_bottom = 1.005 * x.p;
  EXPECT_TRUE(analyseSteadyState(s, 2.0, 1.0).pressure.balanced);
}

TEST(SteadyState, PreshearSamplesAreNeverInTheWindow) {
  // 5 strains of pre-shear at another H, mu and phi, then a stationary state.
  auto s = noisyState(
      20, [](double) { return 0.80; }, 15);
  for (auto& x : s)
    if (x.strain <= 5 + 1e-9) {
      x.preshear = 1, x.H = 45, x.phi = 0.75;
      x.sigma = x.sigma_bottom = 0.8, x.mu = x.sigma / x.p;
    }
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_NEAR(st.preshearEnd, 5.0, 1e-9);
  EXPECT_TRUE(st.reached) << joined(st.reasons);
  EXPECT_GE(st.startStrain, 5.0 - 1e-9);
  EXPECT_NEAR(st.values.at("preshear").mean, 0.0, 0.0);
  EXPECT_NEAR(st.values.at("H").mean, 40, 0.05);
  // Not steady: the fallback is the second half of what follows the pre-shear.
  for (auto& x : s) x.phi += 0.002 * x.strain;
  const SteadyState drift = analyseSteadyState(s, 2.0, 1.0);
  EXPECT_FALSE(drift.reached);
  EXPECT_NEAR(drift.startStrain, 12.5, 1e-9);
  EXPECT_EQ(drift.values.at("preshear").mean, 0.0);
}

TEST(SteadyState, TooFewBlocksIsNotAStatePoint) {
  const auto s = noisyState(
      3.5, [](double) { return 0.80; }, 16);
  SteadyCriteria c;
  c.transientBlock = 1.0, c.errorBlock = 1.0;
  const SteadyState st = analyseSteadyState(s, c);
  EXPECT_FALSE(st.reached);
  EXPECT_TRUE(anyContains(st.reasons, "only 1 block of 1 strain (need 4)")) << joined(st.reasons);
  // The longest window starts where the block test passed: it lacks the rest of 4 strains.
  ASSERT_GE(st.transientEnd, 0.0);
  EXPECT_NEAR(st.moreStrain, 4 - (3.5 - st.transientEnd), 1e-9);
  EXPECT_EQ(st.moreStrainQuantity, "blocks");
  // Three blocks of 2 strain in the second half where 7 are asked for, in words.
  c.errorBlock = 2.0, c.minBlocks = 7;
  const auto longer = noisyState(
      12.5, [](double) { return 0.80; }, 17);
  const SteadyState three = analyseSteadyState(longer, c);
  EXPECT_FALSE(three.reached);
  EXPECT_TRUE(anyContains(three.reasons, "only 3 blocks of 2 strain (need 7)"))
      << joined(three.reasons);
}

TEST(SteadyState, MoreStrainEstimateOfAnExponentialRelaxation) {
  // phi approaches 0.8 from below as 0.03 exp(-t / tau) under sample noise 0.002 (20 samples per
  // 1-strain block: block scatter 0.002 / sqrt(20), error of a 4-block window half that). It is
  // settled once 0.03 exp(-t / tau) is below that error, and then needs a 4-block window.
  for (const double tau : {3.0, 6.0}) {
    const double run = 3 * tau;
    const auto s = noisyState(
        run, [&](double t) { return 0.80 - 0.03 * std::exp(-t / tau); }, 18);
    const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
    ASSERT_FALSE(st.reached) << "tau " << tau;
    const double error = 0.002 / std::sqrt(20.0) / 2;
    const double truth = tau * std::log(0.03 / error) + 4 - run;
    EXPECT_EQ(st.moreStrainQuantity, "phi") << st.moreStrainMethod;
    EXPECT_GT(st.moreStrain, 0.5 * truth) << "tau " << tau << ": " << st.moreStrainMethod;
    EXPECT_LT(st.moreStrain, 2.0 * truth) << "tau " << tau << ": " << st.moreStrainMethod;
  }
}

TEST(Summary, SteadyStateSaysWhyAWindowIsNotAStatePoint) {
  auto s = noisyState(
      20, [](double t) { return 0.80 + 0.002 * t; }, 20);
  for (auto& x : s) x.p_bottom = x.p + 0.3;
  Scene scene;
  scene.name = "synthetic";
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  const nlohmann::json j = summaryJson(scene, st, RunCost{}, {});
  const auto& ss = j.at("steady_state");
  EXPECT_FALSE(ss.at("reached").get<bool>());
  for (const char* key : {"start_strain", "end_strain", "samples", "blocks", "block_strain"})
    EXPECT_TRUE(ss.at(key).is_number()) << key;
  ASSERT_TRUE(ss.at("reasons").is_array());
  EXPECT_GE(ss.at("reasons").size(), 2u);
  EXPECT_TRUE(ss.at("more_strain_estimate").is_number());
  EXPECT_TRUE(ss.at("more_strain_quantity").is_string());
  for (const char* q : {"H", "phi", "mu", "p_bottom"})
    for (const char* key : {"per_strain", "error", "change_over_window", "significant"})
      EXPECT_TRUE(ss.at("drift").at(q).contains(key)) << q << " " << key;
  EXPECT_TRUE(ss.at("drift").at("phi").at("significant").get<bool>());
  const auto& fb = ss.at("force_balance");
  for (const char* key : {"p_top", "p_bottom", "difference", "error", "sigma_top", "sigma_bottom"})
    EXPECT_TRUE(fb.at(key).is_number()) << key;
  EXPECT_FALSE(fb.at("pressure_balanced").get<bool>());
  EXPECT_NE(ss.at("note").get<std::string>().find("2 sigma_slope"), std::string::npos);
  for (const char* key : {"mu", "mu_bottom", "J", "Dt_visc", "Dt_slid", "Dt_roll", "Dt_cont",
                          "cont_visc_ratio", "phi", "H"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j.at(key).contains("mean") && j.at(key).contains("error")) << key;
  }
  EXPECT_FALSE(j.contains("preshear"));
  EXPECT_NEAR(j.at("mu").at("mean").get<double>(), st.values.at("mu").mean, 0.0);
}

TEST(Summary, SteadyStateOfAStatePointHasNoReasonsAndNoEstimate) {
  const auto s = noisyState(
      20, [](double) { return 0.80; }, 12);
  const SteadyState st = analyseSteadyState(s, 2.0, 1.0);
  ASSERT_TRUE(st.reached);
  const nlohmann::json ss = steadyStateJson(st);
  EXPECT_TRUE(ss.at("reached").get<bool>());
  EXPECT_TRUE(ss.at("reasons").empty());
  EXPECT_TRUE(ss.at("more_strain_estimate").is_null());
  EXPECT_TRUE(ss.at("force_balance").at("pressure_balanced").get<bool>());
}

TEST(Summary, ReportLinesSayWhatFailedAndHowMuchMore) {
  auto s = noisyState(
      20, [](double t) { return 0.80 + 0.002 * t; }, 20);
  const auto lines = steadyStateReport(analyseSteadyState(s, 2.0, 1.0));
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.front().find("NOT reached"), std::string::npos) << joined(lines);
  EXPECT_TRUE(anyContains(lines, "not steady: phi drifts by")) << joined(lines);
  EXPECT_TRUE(anyContains(lines, "phi 0.02")) << joined(lines);  // the drift line
  EXPECT_TRUE(anyContains(lines, "force balance: p bottom")) << joined(lines);
  EXPECT_TRUE(anyContains(lines, "more strain needed (phi")) << joined(lines);

  const auto ok = steadyStateReport(analyseSteadyState(noisyState(
                                                           20, [](double) { return 0.8; }, 12),
                                                       2.0, 1.0));
  EXPECT_NE(ok.front().find("steady state reached: strain"), std::string::npos) << joined(ok);
  EXPECT_FALSE(anyContains(ok, "more strain")) << joined(ok);
  EXPECT_TRUE(anyContains(ok, ": balanced")) << joined(ok);
}

}  // namespace
}  // namespace shearlab
