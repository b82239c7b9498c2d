// `shearlab sweep` end to end on four short points (two chains of two): the table's columns and
// physics, resuming after a stop, a failed point that does not stop the others, and
// `--collect` over chains run by separate processes (as Slurm array tasks run them).
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace shearlab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const char kFourPoints[] = R"({"preset": "%s/presets/demo.json",
  "set": {"N": 100, "strain": %g, "checkpoint_seconds": 1},
  "grid": {"mu_p": [0, 1], "J": [0.1, 0.03]}})";

std::string sweepFile(const std::string& dir, const std::string& extra = "", double strain = 3) {
  char text[1024];
  std::snprintf(text, sizeof text, kFourPoints, SHEARLAB_SOURCE_DIR, strain);
  std::string s = text;
  if (!extra.empty()) s.insert(s.rfind('}'), ", " + extra);
  const std::string file = dir + "/sweep.json";
  cli::writeFile(file, s);
  return file;
}

// The table without its wall times, which no two runs share.
json tableOf(const std::string& dir) {
  json t = json::parse(cli::slurp(dir + "/sweep.json"))["points"];
  for (json& row : t) row.erase("wall_seconds");
  return t;
}

json uninterruptedTable(const std::string& name, double strain) {
  const std::string dir = cli::scratchDir(name);
  const auto r =
      cli::run({"sweep", sweepFile(dir, "", strain), "--out", dir + "/out", "--jobs", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  return tableOf(dir + "/out");
}

// One uninterrupted sweep, the reference the other tests compare with.
const json& reference() {
  static const json table = uninterruptedTable("sweep_reference", 3);
  return table;
}

TEST(Sweep, TableHasEveryColumnAndContactDissipationGrowsWithFriction) {
  const json& t = reference();
  ASSERT_EQ(t.size(), 4u);
  for (const char* column : {"point",
                             "chain",
                             "status",
                             "steady",
                             "mu_p",
                             "J_set",
                             "N",
                             "seed",
                             "strain",
                             "mu",
                             "mu_err",
                             "phi",
                             "phi_err",
                             "J",
                             "J_err",
                             "L",
                             "L_T",
                             "L_R",
                             "chi",
                             "z",
                             "p",
                             "Dt_visc",
                             "Dt_cont",
                             "Dt_slid",
                             "Dt_roll",
                             "cont_visc_ratio",
                             "cont_visc_ratio_err",
                             "roll_slid_ratio",
                             "energy_residual",
                             "particle_steps",
                             "dir"})
    for (const json& row : t) EXPECT_TRUE(row.contains(column)) << column;
  for (const json& row : t) {
    EXPECT_EQ(row["status"], "done");
    EXPECT_GT(row["mu"].get<double>(), 0);
    EXPECT_GT(row["phi"].get<double>(), 0.3);
    EXPECT_LT(row["phi"].get<double>(), 0.9);
    EXPECT_TRUE(fs::exists(cli::scratchDir("unused") + "/../sweep_reference/out/" +
                           row["dir"].get<std::string>() + "/summary.json"));
  }
  // Same J, more friction: more of the power goes into the contacts (D_cont / D_visc).
  for (const double J : {0.1, 0.03}) {
    double frictionless = -1, frictional = -1;
    for (const json& row : t)
      if (row["J_set"] == J)
        (row["mu_p"] == 0 ? frictionless : frictional) = row["cont_visc_ratio"].get<double>();
    EXPECT_GT(frictional, frictionless + 1e-3) << "J = " << J;
  }
  // The second point of each chain started from the first's state.
  const std::string dir = cli::scratchDir("unused") + "/../sweep_reference/out/points/";
  const json record = json::parse(cli::slurp(dir + "mu_p1_J0.03/sweep_point.json"));
  EXPECT_EQ(record["warm_start_from"], "mu_p1_J0.1");
  EXPECT_NE(cli::slurp(dir + "mu_p1_J0.03/observables.jsonl").find("\"started_from\""),
            std::string::npos);
}

TEST(Sweep, StoppedMidwayAndRunAgainGivesTheSameTable) {
  // Ten times the reference's strain: at 3 a point ran ~0.1 s, and under load it ended before
  // the stop below reached it (CI-like load, 2026-12-17).
  constexpr double kStrain = 30;
  const std::string dir = cli::scratchDir("sweep_resume");
  const std::string file = sweepFile(dir, "", kStrain);
  const pid_t pid =
      cli::start({"sweep", file, "--out", dir + "/out", "--jobs", "1"}, dir + "/first.err");
  // Stop it while the second point runs: that run checkpoints as it stops.
  const std::string second = dir + "/out/points/mu_p0_J0.03/";
  ASSERT_TRUE(cli::waitFor([&] { return fs::exists(second + "observables.jsonl"); }, 60));
  kill(pid, SIGTERM);
  EXPECT_EQ(cli::wait(pid), 143) << cli::slurp(dir + "/first.err");
  EXPECT_TRUE(fs::exists(second + "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(second + "summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/out/points/mu_p1_J0.03/summary.json"));
  const auto again = cli::run({"sweep", file, "--out", dir + "/out", "--jobs", "2"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("resumed"), std::string::npos) << again.err;
  EXPECT_EQ(tableOf(dir + "/out"), uninterruptedTable("sweep_resume_reference", kStrain));
}

TEST(Sweep, AFailedPointIsReportedAndTheOthersFinish) {
  const std::string dir = cli::scratchDir("sweep_failure");
  const std::string file =
      sweepFile(dir, R"("points": [{"mu_p": 1, "J": 0.2, "max_overlap": 0.003}])");
  const auto r = cli::run({"sweep", file, "--out", dir + "/out", "--jobs", "2"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("max_overlap"), std::string::npos) << r.err;
  const json t = json::parse(cli::slurp(dir + "/out/sweep.json"))["points"];
  ASSERT_EQ(t.size(), 5u);
  int done = 0;
  for (const json& row : t) {
    if (row["point"] == "max_overlap0.003_mu_p1_J0.2") {
      EXPECT_EQ(row["max_overlap"], 0.003);
      EXPECT_EQ(row["status"], "failed");
      EXPECT_NE(row["diagnosis"].get<std::string>().find("overlap"), std::string::npos);
    } else {
      done += row["status"] == "done";
    }
  }
  EXPECT_EQ(done, 4);
  // Run again: the failed point is reported, not rerun, and the table is unchanged.
  const auto again = cli::run({"sweep", file, "--out", dir + "/out"});
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("1 failed before"), std::string::npos) << again.err;
}

TEST(Sweep, CollectMergesChainsRunBySeparateProcesses) {
  const std::string dir = cli::scratchDir("sweep_collect");
  const std::string file = sweepFile(dir);
  const pid_t a = cli::start({"sweep", file, "--out", dir + "/out", "--chain", "0"}, dir + "/a");
  const pid_t b = cli::start({"sweep", file, "--out", dir + "/out", "--chain", "1"}, dir + "/b");
  EXPECT_EQ(cli::wait(a), 0) << cli::slurp(dir + "/a");
  EXPECT_EQ(cli::wait(b), 0) << cli::slurp(dir + "/b");
  EXPECT_FALSE(fs::exists(dir + "/out/sweep.csv"));  // a task runs its chain, nothing else
  const auto c = cli::run({"sweep", "--collect", dir + "/out"});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(tableOf(dir + "/out"), reference());
  const std::string csv = cli::slurp(dir + "/out/sweep.csv");
  EXPECT_EQ(csv.rfind("point,chain,status,steady,mu_p,J_set,N,seed,strain,mu,mu_err,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
}

TEST(Sweep, RefusesAFolderOfAnotherSweepAndBadInput) {
  const std::string dir = cli::scratchDir("sweep_refuse");
  const std::string file = sweepFile(dir);
  ASSERT_EQ(cli::run({"sweep", file, "--out", dir + "/out", "--chain", "1"}).code, 0);
  const std::string other = dir + "/other.json";
  std::string text = cli::slurp(file);
  text.replace(text.find("\"strain\": 3"), 11, "\"strain\": 4");
  cli::writeFile(other, text);
  const auto r = cli::run({"sweep", other, "--out", dir + "/out"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds another sweep"), std::string::npos) << r.err;
  const auto forced = cli::run({"sweep", other, "--out", dir + "/out", "--force"});
  EXPECT_EQ(forced.code, 2);
  EXPECT_NE(forced.err.find("started with other settings"), std::string::npos) << forced.err;
  const auto missing = cli::run({"sweep", dir + "/nothing.json"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("cannot read sweep file"), std::string::npos) << missing.err;
  EXPECT_EQ(cli::run({"sweep", "--collect", dir}).code, 2);
  EXPECT_EQ(cli::run({"sweep", file, "--chain", "7", "--out", dir + "/out"}).code, 2);
}

TEST(Sweep, TheEstimateNamesTheFasterRouteForItsLowJPoints) {
  const std::string dir = cli::scratchDir("sweep_route");
  const std::string low = dir + "/low.json";
  cli::writeFile(low, std::string(R"({"preset": ")") + SHEARLAB_SOURCE_DIR +
                          R"(/presets/demo.json", "set": {"N": 100, "strain": 1},
                             "grid": {"J": [1e-4, 1e-3, 1e-2]}})");
  const auto r = cli::run({"sweep", low, "--estimate"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 of the 3 points"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(R"("integrator":"overdamped_implicit")"), std::string::npos) << r.err;
  const auto high = cli::run({"sweep", sweepFile(dir), "--estimate"});  // J 0.1 and 0.03
  ASSERT_EQ(high.code, 0) << high.err;
  EXPECT_EQ(high.err.find("faster route"), std::string::npos) << high.err;
}

}  // namespace
}  // namespace shearlab
