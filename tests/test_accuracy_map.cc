// tools/accuracy_map.py on a synthetic sweep.csv whose deviations are known: an integrator
// setting run at several seeds is compared with the explicit step seed by seed, and a
// one-seed point with the explicit run at its own seed and stiffness. tools/seed_yardstick.py
// on a map whose seed scatter is known.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"
#include "python_support.h"

namespace shearlab {
namespace {

using nlohmann::json;

// Runs tools/`script` with `args` on Debian's python3; its exit code, and its output in
// dir/tool.out.
int runTool(const std::string& script, const std::string& args, const std::string& dir) {
  const std::string cmd = "'" + python::interpreter() + "' -B '" + SHEARLAB_SOURCE_DIR + "/tools/" +
                          script + "' " + args + " > '" + dir + "/tool.out' 2>&1";
  return std::system(cmd.c_str());
}

// mu and phi of the explicit step at the default stiffness, seeds 7, 8, 9; the implicit step's
// at each seed is these plus kOffset (mu) and kOffset / 10 (phi).
const double kExplicitPhi[] = {0.7250, 0.7236, 0.7251}, kExplicitMu[] = {0.730, 0.757, 0.723};
const double kOffset[] = {-0.010, 0.020, 0.005};

std::string row(const std::string& name, int seed, double mu, double phi, const std::string& delta,
                const std::string& integrator, const std::string& dtFactor,
                const std::string& tolerance = "") {
  return name + ",0,done,true,0.5,0.01,1000," + std::to_string(seed) + ",14," + std::to_string(mu) +
         ",0.01," + std::to_string(phi) + ",0.0004,0.89,0.01,0.284,0.002,7," + "7e7,points/" +
         name + ",," + dtFactor + "," + delta + "," + integrator + "," + tolerance + "\n";
}

std::string syntheticSweep() {
  std::string csv =
      "point,chain,status,steady,mu_p,J_set,N,seed,strain,mu,mu_err,phi,phi_err,L,L_err,chi,"
      "chi_err,wall_seconds,particle_steps,dir,diagnosis,dt_factor,Delta,integrator,"
      "implicit_tolerance\n";
  for (int i = 0; i < 3; ++i) {
    const int seed = 7 + i;
    csv +=
        row("explicit" + std::to_string(seed), seed, kExplicitMu[i], kExplicitPhi[i], "", "", "");
    csv += row("implicit" + std::to_string(seed), seed, kExplicitMu[i] + kOffset[i],
               kExplicitPhi[i] + kOffset[i] / 10, "", "overdamped_implicit", "30");
  }
  // At Delta 1e-4 the explicit step at seeds 7 and 8, the implicit one at seed 8 only.
  csv += row("stiff7", 7, 0.70, 0.7100, "0.0001", "", "");
  csv += row("stiff8", 8, 0.74, 0.7300, "0.0001", "", "");
  csv += row("stiffimplicit8", 8, 0.75, 0.7320, "0.0001", "overdamped_implicit", "30");
  // Seeds 8 and 9 against the explicit step's 7 and 8: one shared seed, no paired deviation.
  for (int seed : {8, 9})
    csv += row("stiffimplicit20_" + std::to_string(seed), seed, 0.75, 0.7320, "0.0001",
               "overdamped_implicit", "20");
  // Another input the setting's label leaves out: a setting of its own, not a fourth seed.
  csv += row("tolerance7", 7, 0.9, 0.80, "", "overdamped_implicit", "30", "0.001");
  return csv;
}

// The integrator entry with this label and these seeds.
const json* entry(const json& map, const std::string& setting, const json& seeds) {
  for (const json& e : map["integrator"])
    if (e["setting"] == setting && e["seeds"] == seeds) return &e;
  return nullptr;
}

TEST(AccuracyMap, ComparesAnIntegratorWithTheExplicitStepSeedBySeed) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("matplotlib");
  const std::string dir = cli::scratchDir("accuracy_map");
  cli::writeFile(dir + "/sweep.csv", syntheticSweep());
  ASSERT_EQ(runTool("accuracy_map.py", "'" + dir + "' '" + dir + "/out'", dir), 0)
      << cli::slurp(dir + "/tool.out");
  const json map = json::parse(cli::slurp(dir + "/out/accuracy.json"));

  const json* implicit = entry(map, "implicit, dt_factor 30", {7, 8, 9});
  ASSERT_NE(implicit, nullptr) << "one entry for the setting's three seeds\n"
                               << map["integrator"].dump(1);
  EXPECT_NE(entry(map, "implicit, dt_factor 30", {7}), nullptr) << "the other tolerance's own";
  const json* reference = entry(map, "overdamped_explicit", {7, 8, 9});
  ASSERT_NE(reference, nullptr) << "the reference row at the seeds it is paired with";
  EXPECT_NEAR((*implicit)["phi"]["mean"].get<double>() - (*reference)["phi"]["mean"].get<double>(),
              (*implicit)["phi"]["deviation"].get<double>(), 1e-9);
  // The paired differences are exactly the offsets: their mean, and its standard error.
  const double mean = (kOffset[0] + kOffset[1] + kOffset[2]) / 3;
  double var = 0;
  for (double d : kOffset) var += (d - mean) * (d - mean);
  const double stderrOfMean = std::sqrt(var / 2 / 3);
  EXPECT_NEAR((*implicit)["mu"]["deviation"].get<double>(), mean, 1e-9);
  EXPECT_NEAR((*implicit)["mu"]["sigma"].get<double>(), stderrOfMean, 1e-9);
  EXPECT_NEAR((*implicit)["phi"]["deviation"].get<double>(), mean / 10, 1e-9);
  EXPECT_NEAR((*implicit)["phi"]["sigma"].get<double>(), stderrOfMean / 10, 1e-9);

  const json* stiff = entry(map, "implicit, dt_factor 30, Delta 0.0001", {8});
  ASSERT_NE(stiff, nullptr) << map["integrator"].dump(1);
  EXPECT_NEAR((*stiff)["phi"]["deviation"].get<double>(), 0.7320 - 0.7300, 1e-9)
      << "against the explicit run at its own seed (8) and stiffness";
  EXPECT_NEAR((*stiff)["phi"]["sigma"].get<double>(), std::hypot(0.0004, 0.0004), 1e-9);
  const json* unpaired = entry(map, "implicit, dt_factor 20, Delta 0.0001", {8, 9});
  ASSERT_NE(unpaired, nullptr) << map["integrator"].dump(1);
  EXPECT_TRUE((*unpaired)["phi"]["deviation"].is_null())
      << "one shared seed is no deviation of two: " << (*unpaired)["phi"].dump();
}

TEST(AccuracyMap, SeedYardstickDividesByTheScatterOfADifference) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("numpy");
  const std::string dir = cli::scratchDir("seed_yardstick");
  // Seed means 1, 2, 3 in mu (s.d. 1) and 0.1, 0.2, 0.3 in phi (s.d. 0.1); one setting
  // 2 sqrt 2 away in mu and -sqrt 2 / 10 in phi: 2 and -1 scatters of a difference.
  json map;
  for (int k = 0; k < 3; ++k) {
    json e = {{"setting", std::to_string(7 + k)}, {"reference", k == 0}};
    for (const char* o : {"mu", "phi", "L", "chi"}) {
      const double scale = std::string(o) == "phi" ? 0.1 : 1.0;
      e[o] = {{"mean", scale * (k + 1)}, {"deviation", scale * k}};
    }
    map["seed"].push_back(e);
  }
  json row = {{"setting", "0.2"}, {"reference", false}};
  row["mu"] = {{"deviation", 2 * std::sqrt(2.0)}};
  row["phi"] = {{"deviation", -std::sqrt(2.0) / 10}};
  row["L"] = {{"deviation", nullptr}};  // a NaN the map tool wrote as null
  json paired = row;  // its paired standard error is its yardstick, not the seed scatter
  paired["setting"] = "0.3";
  paired["seeds"] = {7, 8};
  map["dt_factor"] = {json{{"setting", "0.05"}, {"reference", true}}, row, paired};
  cli::writeFile(dir + "/accuracy.json", map.dump());
  ASSERT_EQ(runTool("seed_yardstick.py", "'" + dir + "/accuracy.json'", dir), 0)
      << cli::slurp(dir + "/tool.out");
  const std::string out = cli::slurp(dir + "/tool.out");
  EXPECT_NE(out.find("mu 1, phi 0.1"), std::string::npos) << out;
  EXPECT_NE(out.find("| dt_factor | 0.2 | +2.0 | -1.0 | - |"), std::string::npos) << out;
  EXPECT_EQ(out.find("| dt_factor | 0.05 |"), std::string::npos) << "the reference has no row";
  EXPECT_NE(out.find("| dt_factor | 0.3 (seeds [7, 8]) | paired |"), std::string::npos) << out;
}

}  // namespace
}  // namespace shearlab
