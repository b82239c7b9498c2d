// The fits behind `shearlab figures` (tools/figures/fitting.py) against synthetic data whose
// answers are known: a power law with noise, phi_c of phi(J) = phi_c - a J^b, and the J where
// D_cont / D_visc crosses 1. Each test runs one Python snippet that prints the fits as JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "figures_support.h"

namespace shearlab {
namespace {

using nlohmann::json;

json fits(const std::string& body, const std::string& name) {
  const python::Output py = python::run(figures::prologue() + body, cli::scratchDir(name));
  EXPECT_EQ(py.code, 0) << py.out;
  try {
    return json::parse(py.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what() << "\n" << py.out;
    return json();
  }
}

TEST(FiguresFitting, PowerLawRecoversAKnownExponentWithItsError) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("numpy");
  // y = 2 J^-1/2 with 3 % log-normal noise over four decades; twenty noise seeds.
  const json r = fits(R"(
import numpy as np, fitting
J = np.logspace(-5, -1, 13)
out = {"seeds": []}
for seed in range(20):
    rng = np.random.default_rng(seed)
    y = 2 * J**-0.5 * np.exp(0.03 * rng.normal(size=J.size))
    out["seeds"].append(fitting.power_law(J, y))
out["exact"] = fitting.power_law(J, 2 * J**-0.5)
out["weighted"] = fitting.power_law(J, 0.7 * J**0.13, 0.01 * 0.7 * J**0.13)
out["two_points"] = fitting.power_law([1e-3, 1e-2], [1.0, 2.0])
out["with_gaps"] = fitting.power_law([1e-3, 1e-2, float("nan"), 1e-1, 1], [1, 10, 5, 100, -1])
print(json.dumps(out))
)",
                      "fit_power");
  ASSERT_TRUE(r.is_object());
  int within2Sigma = 0;
  for (const json& f : r["seeds"]) {
    const double k = f["exponent"], err = f["exponent_err"];
    EXPECT_NEAR(k, -0.5, 0.02);  // 3 % noise, 13 points: sigma ~ 0.005
    EXPECT_GT(err, 0.001);
    EXPECT_LT(err, 0.02);
    within2Sigma += std::abs(k + 0.5) < 2 * err;
    EXPECT_NEAR(f["prefactor"].get<double>(), 2.0, 0.15);
  }
  EXPECT_GE(within2Sigma, 16) << "the error bar covers the truth ~95 % of the time";
  EXPECT_NEAR(r["exact"]["exponent"].get<double>(), -0.5, 1e-12);
  EXPECT_NEAR(r["exact"]["prefactor"].get<double>(), 2.0, 1e-10);
  EXPECT_NEAR(r["weighted"]["exponent"].get<double>(), 0.13, 1e-10);
  EXPECT_TRUE(r["two_points"].is_null()) << "two points give no error: no fit";
  EXPECT_EQ(r["with_gaps"]["n"], 3) << "NaN and non-positive values are left out";
  EXPECT_NEAR(r["with_gaps"]["exponent"].get<double>(), 1.0, 1e-12);
}

TEST(FiguresFitting, PhiCIsRecoveredFromSyntheticPhiOfJ) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("numpy");
  // phi = 0.82 - 0.4 J^0.35 with absolute noise 2e-4 (a block error of a 1000-disk run).
  const json r = fits(R"(
import numpy as np, fitting
J = np.logspace(-5, -1, 9)
exact = 0.82 - 0.4 * J**0.35
out = {"exact": fitting.phi_c_fit(J, exact), "noisy": []}
for seed in range(10):
    rng = np.random.default_rng(100 + seed)
    out["noisy"].append(fitting.phi_c_fit(J, exact + 2e-4 * rng.normal(size=J.size),
                                          np.full(J.size, 2e-4)))
# The sliding form's larger exponent, and mu = mu_c + a J^b (sign +1).
out["sliding"] = fitting.phi_c_fit(J, 0.80 - 2.0 * J**(2 / 3))
out["mu"] = fitting.critical_law(J, 0.3 + 1.2 * J**0.4, sign=+1.0)
out["three_points"] = fitting.phi_c_fit(J[:3], exact[:3])
print(json.dumps(out))
)",
                      "fit_phi_c");
  ASSERT_TRUE(r.is_object());
  EXPECT_NEAR(r["exact"]["phi_c"].get<double>(), 0.82, 1e-6);
  EXPECT_NEAR(r["exact"]["gamma_phi"].get<double>(), 0.35, 1e-5);
  EXPECT_NEAR(r["exact"]["a"].get<double>(), 0.4, 1e-5);
  int within3Sigma = 0;
  for (const json& f : r["noisy"]) {
    const double phiC = f["phi_c"], err = f["phi_c_err"];
    EXPECT_NEAR(phiC, 0.82, 0.0015);  // the fit's phi_c error is ~2e-4 here
    EXPECT_NEAR(f["gamma_phi"].get<double>(), 0.35, 0.04);
    EXPECT_GT(err, 0.0);
    within3Sigma += std::abs(phiC - 0.82) < 3 * err;
  }
  EXPECT_GE(within3Sigma, 9);
  EXPECT_NEAR(r["sliding"]["phi_c"].get<double>(), 0.80, 1e-6);
  EXPECT_NEAR(r["sliding"]["gamma_phi"].get<double>(), 2.0 / 3, 1e-5);
  EXPECT_NEAR(r["mu"]["y_c"].get<double>(), 0.3, 1e-6);
  EXPECT_NEAR(r["mu"]["b"].get<double>(), 0.4, 1e-5);
  EXPECT_TRUE(r["three_points"].is_null()) << "three parameters need four points";
}

TEST(FiguresFitting, TheRegimeBoundaryIsInterpolatedOnLogAxesWhereTheRatioCrossesOne) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("numpy");
  const json r = fits(R"(
import numpy as np, fitting
J = np.array([1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4])
out = {
    # A power law in J is a straight line on log axes: the interpolation is exact.
    "power": fitting.regime_boundary(J, (J / 2e-3) ** -0.6),
    # Any other shape: the crossing lies between the bracketing points.
    "curved": fitting.regime_boundary(J, 1 + np.log(5e-4 / J)),
    "order": fitting.regime_boundary(J[::-1], ((J / 2e-3) ** -0.6)[::-1]),
    "never": fitting.regime_boundary(J, 0.5 * J / J),
    "above": fitting.regime_boundary(J, 3 + J),
    "at_one": fitting.regime_boundary(J, np.where(J == 1e-2, 1.0, (J / 1e-2) ** -1.0)),
    "two": fitting.boundary_crossings(J, np.array([0.5, 0.8, 2.0, 0.7, 0.4, 1.5, 3.0])),
    "one_point": fitting.regime_boundary([1e-3], [2.0]),
}
print(json.dumps(out))
)",
                      "fit_boundary");
  ASSERT_TRUE(r.is_object());
  EXPECT_NEAR(r["power"].get<double>(), 2e-3, 2e-3 * 1e-9);
  EXPECT_GT(r["curved"].get<double>(), 3e-4);
  EXPECT_LT(r["curved"].get<double>(), 1e-3);
  EXPECT_NEAR(r["order"].get<double>(), 2e-3, 2e-3 * 1e-9) << "the input order does not matter";
  EXPECT_TRUE(r["never"].is_null());
  EXPECT_TRUE(r["above"].is_null());
  EXPECT_NEAR(r["at_one"].get<double>(), 1e-2, 1e-14);
  ASSERT_EQ(r["two"].size(), 3u) << r["two"];
  EXPECT_GT(r["two"][0].get<double>(), r["two"][1].get<double>()) << "largest J first";
  EXPECT_TRUE(r["one_point"].is_null());
}

}  // namespace
}  // namespace shearlab
