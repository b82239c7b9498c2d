// The engine's Run: stepping in batches of any size takes the same samples as stepping one by
// one; live edits are validated against the schema, logged as events and survive a resume.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engine/run/run.h"
#include "test_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string scratchFolder(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("shearlab_run_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  return dir.string();
}

Scene tiny() {
  Scene s = testing::quickScene(120, 0.5, 0.05, 0.6);
  s.name = "tiny";
  return s;
}

std::unique_ptr<Run> startRun(const std::string& folder) {
  RunStart start;
  start.folder = folder;
  start.threads = 1;
  return Run::create(tiny(), start);
}

std::vector<std::string> sampleLines(const std::string& log) {
  std::ifstream f(log);
  std::vector<std::string> lines;
  std::string line;
  std::getline(f, line);  // header: names its folder-independent scene only
  while (std::getline(f, line)) lines.push_back(line);
  return lines;
}

TEST(Run, BatchSizeDoesNotChangeTheSamples) {
  const std::string a = scratchFolder("batch1"), b = scratchFolder("batch997");
  auto one = startRun(a), many = startRun(b);
  int samplesOne = 0, samplesMany = 0;
  while (!one->simulation().done()) samplesOne += one->advance(1).samples;
  while (!many->simulation().done()) samplesMany += many->advance(997).samples;
  EXPECT_EQ(samplesOne, samplesMany);
  EXPECT_EQ(samplesOne, 12);  // 0.6 strain / 0.05
  EXPECT_EQ(sampleLines(a + "/observables.jsonl"), sampleLines(b + "/observables.jsonl"));
}

TEST(Run, EditsAreValidatedAgainstTheSchema) {
  auto run = startRun(scratchFolder("validate"));
  run->advance(10);
  try {
    run->setParameter("mu_p", 1000.0, "test");
    FAIL() << "mu_p = 1000 is out of range";
  } catch (const RunInputError& e) {
    EXPECT_NE(std::string(e.what()).find("mu_p"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 100]"), std::string::npos) << e.what();
  }
  try {
    run->setParameter("N", 300, "test");
    FAIL() << "N defines the particles";
  } catch (const RunInputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot change while the run steps"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(run->setParameter("mu", 0.1, "test"), RunInputError);  // unknown: mu_p meant
  EXPECT_EQ(run->scene().mu_p, 0.5) << "a refused edit changes nothing";
}

TEST(Run, AnEditIsLoggedAndAResumedRunContinuesWithIt) {
  // Reference: one run with an edit at step 2000, uninterrupted.
  const std::string ref = scratchFolder("edit_ref"), cut = scratchFolder("edit_cut");
  auto a = startRun(ref);
  while (a->simulation().phase() != Phase::Shear) a->advance(100000);  // through preparation
  a->advance(2000);
  a->setParameter("mu_p", 1.0, "script");
  while (!a->simulation().done()) a->advance(500);
  // The same, checkpointed right after the edit and resumed in a new Run.
  auto b = startRun(cut);
  while (b->simulation().phase() != Phase::Shear) b->advance(100000);
  b->advance(2000);
  b->setParameter("mu_p", 1.0, "script");
  b->advance(300);
  b->checkpoint();
  b.reset();
  auto resumed = Run::resume(cut, false, 1);
  EXPECT_EQ(resumed->scene().mu_p, 1.0) << "the checkpoint carries the edited scene";
  while (!resumed->simulation().done()) resumed->advance(500);

  const LogContents log = readObservableLog(ref + "/observables.jsonl");
  ASSERT_EQ(log.events.size(), 1u);
  const json& e = log.events.front();
  EXPECT_EQ(e.at("field"), "mu_p");
  EXPECT_EQ(e.at("old"), 0.5);
  EXPECT_EQ(e.at("new"), 1.0);
  EXPECT_EQ(e.at("source"), "script");
  EXPECT_GT(e.at("step").get<int64_t>(), 0);
  EXPECT_EQ(log.samples.size(), 12u) << "events are not samples";
  EXPECT_EQ(sampleLines(ref + "/observables.jsonl"), sampleLines(cut + "/observables.jsonl"))
      << "resumed after an edit: the same log, bit for bit";
}

TEST(Run, UntilSteadyEndsTheShearAtTheFirstSteadyWindow) {
  Scene s = testing::quickScene(200, 0.0, 0.05, 40.0);
  s.until_steady = true;
  RunStart start;
  start.folder = scratchFolder("until_steady");
  start.threads = 1;
  auto run = Run::create(s, start);
  bool steady = false;
  while (!run->simulation().done()) steady = run->advance(4096).steadyReached || steady;
  ASSERT_TRUE(steady) << "frictionless J = 0.05 settles well within 40 strains";
  EXPECT_LT(run->simulation().strain(), 39.0);
  EXPECT_TRUE(analyseSteadyState(run->simulation().samples(), criteriaOf(s)).reached);
}

}  // namespace
}  // namespace shearlab
