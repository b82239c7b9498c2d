// The sweep plan: grid expansion, chains down in J, folder names, validation that names the
// field, the per-point run arguments and the Slurm job array script.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "cli_support.h"
#include "engine/run/sweep_plan.h"
#include "ui/slurm_script.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

std::string demoPreset() {
  return std::string(SHEARLAB_SOURCE_DIR) + "/presets/demo.json";
}

SweepPlan planFrom(const std::string& text) {
  const std::string dir = cli::scratchDir("sweep_plan");
  const std::string file = dir + "/s.json";
  cli::writeFile(file, text);
  return loadSweep(file, [](const std::string& p) { return p == "demo" ? demoPreset() : p; });
}

std::string errorOf(const std::string& text) {
  try {
    planFrom(text);
  } catch (const SweepError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepPlan, GridMakesOneChainPerFrictionRunDownInJ) {
  const SweepPlan plan = planFrom(
      R"({"preset": "demo", "set": {"N": 100}, "grid": {"mu_p": [0, 1], "J": [0.01, 0.1, 0.03]}})");
  ASSERT_EQ(plan.points.size(), 6u);
  ASSERT_EQ(plan.chains.size(), 2u);
  for (const auto& chain : plan.chains) {
    ASSERT_EQ(chain.size(), 3u);
    const double mu = plan.points[chain[0]].scene.mu_p;
    for (size_t i = 0; i < chain.size(); ++i) {
      const SweepPoint& p = plan.points[chain[i]];
      EXPECT_EQ(p.scene.mu_p, mu);
      EXPECT_EQ(p.scene.N, 100);
      EXPECT_EQ(p.positionInChain, int(i));
      if (i > 0) {
        EXPECT_LT(p.scene.J, plan.points[chain[i - 1]].scene.J);
        EXPECT_EQ(plan.previousInChain(p), chain[i - 1]);
      } else {
        EXPECT_EQ(plan.previousInChain(p), -1);
      }
    }
  }
  EXPECT_NE(plan.point("mu_p1_J0.03"), nullptr);
  EXPECT_EQ(plan.point("mu_p1_J0.03")->scene.J, 0.03);
  EXPECT_EQ(plan.presetFile, fs::absolute(demoPreset()).lexically_normal().string());
}

TEST(SweepPlan, WithoutWarmStartsEveryPointIsItsOwnChain) {
  const SweepPlan plan = planFrom(
      R"({"preset": "demo", "warm_start": false, "grid": {"mu_p": [0.1], "J": [0.1, 0.01]},
          "points": [{"mu_p": 3, "J": 0.05}]})");
  EXPECT_EQ(plan.points.size(), 3u);
  EXPECT_EQ(plan.chains.size(), 3u);
  EXPECT_EQ(plan.points[2].name, "mu_p3_J0.05");
}

TEST(SweepPlan, ErrorsNameTheFieldAndWhatIsAllowed) {
  EXPECT_NE(errorOf(R"({"grid": {"J": [0.1]}})").find("'preset'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"preset": "demo", "gird": {}})").find("unknown field 'gird'"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"preset": "demo", "grid": {"J": 0.1}})").find("'grid.J'"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"preset": "demo"})").find("no points"), std::string::npos);
  const std::string range = errorOf(R"({"preset": "demo", "grid": {"mu_p": [-1], "J": [0.1]}})");
  EXPECT_NE(range.find("point mu_p-1_J0.1"), std::string::npos) << range;
  EXPECT_NE(range.find("mu_p"), std::string::npos) << range;
  EXPECT_NE(errorOf(R"({"preset": "demo", "points": [{"J": 0.1}, {"J": 0.1}]})").find("same"),
            std::string::npos);
  EXPECT_NE(errorOf("{not json").find("not valid JSON"), std::string::npos);
}

TEST(SweepPlan, PointArgumentsAreAnOrdinaryRun) {
  const SweepPlan plan = planFrom(
      R"({"preset": "demo", "set": {"strain": 3}, "grid": {"mu_p": [1], "J": [0.1, 0.01]}})");
  const SweepPoint& low = *plan.point("mu_p1_J0.01");
  const auto a = pointRunArguments(plan, low, "/d/p", "/d/q", 2);
  const std::vector<std::string> want = {
      "run",   plan.presetFile, "--out", "/d/p",   "--force", "--quiet", "--set",     "strain=3",
      "--set", "mu_p=1",        "--set", "J=0.01", "--from",  "/d/q",    "--threads", "2"};
  EXPECT_EQ(a, want);
  EXPECT_EQ(pointResumeArguments("/d/p", 0),
            (std::vector<std::string>{"run", "--resume", "/d/p", "--quiet"}));
  EXPECT_EQ(pointRecord(plan, low)["warm_start_from"], "mu_p1_J0.1");
}

TEST(SweepPlan, ShippedSweepsAreValidAndCoverTheStudy) {
  const std::string dir = std::string(SHEARLAB_SOURCE_DIR) + "/presets";
  int found = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!isSweepFile(e.path().string())) continue;
    ++found;
    const SweepPlan plan = loadSweep(
        e.path().string(), [&](const std::string& name) { return dir + "/" + name + ".json"; });
    EXPECT_FALSE(plan.description.empty()) << e.path();
    EXPECT_GE(plan.points.size(), 4u) << e.path();
  }
  EXPECT_GE(found, 2);
  const SweepPlan paper = loadSweep(dir + "/sweep-paper.json", [&](const std::string& name) {
    return dir + "/" + name + ".json";
  });
  std::set<double> mus, Js;
  for (const SweepPoint& p : paper.points) {
    mus.insert(p.scene.mu_p);
    Js.insert(p.scene.J);
  }
  EXPECT_EQ(mus, (std::set<double>{0, 0.01, 0.03, 0.1, 0.3, 0.6, 1, 3, 10}));
  EXPECT_LE(*Js.begin(), 1e-4);
  EXPECT_GE(*Js.rbegin(), 1e-1);
  EXPECT_EQ(paper.chains.size(), mus.size()) << "one warm-start chain per friction coefficient";
  EXPECT_FALSE(isSweepFile(dir + "/demo.json"));
}

TEST(SlurmScript, OneArrayTaskPerChainRunningThatChain) {
  const SweepPlan plan =
      planFrom(R"({"preset": "demo", "grid": {"mu_p": [0, 0.1, 1], "J": [0.1, 0.01]}})");
  SlurmOptions o;
  o.partition = "short";
  o.time = "2:00:00";
  o.cpusPerTask = 2;
  const std::string s =
      slurmArrayScript(plan, o, "/opt/bin/shearlab", "/runs/s/sweep.input.json", "/runs/s");
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line :
       {"#SBATCH --array=0-2\n", "#SBATCH --partition=short\n", "#SBATCH --time=2:00:00\n",
        "#SBATCH --cpus-per-task=2\n", "#SBATCH --output=/runs/s/slurm/chain_%a.out\n",
        "exec '/opt/bin/shearlab' sweep '/runs/s/sweep.input.json' --out '/runs/s' --chain "
        "\"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-2}\"\n"})
    EXPECT_NE(s.find(line), std::string::npos) << line << "\nnot in\n" << s;
  SlurmOptions none;
  const std::string d = slurmArrayScript(plan, none, "/b", "/i", "/o");
  EXPECT_EQ(d.find("--partition"), std::string::npos);
  EXPECT_EQ(d.find("--time"), std::string::npos);
}

}  // namespace
}  // namespace shearlab
