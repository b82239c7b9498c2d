// A run in stages (scene field `schedule`): each edit applied and logged once as the strain
// passes it, also across a resume and a rewind; the final summary judges the last stage; bad
// schedules are refused naming the field and the entry; a replay reproduces such a run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "engine/io/preset.h"
#include "engine/io/schedule.h"
#include "engine/run/replay.h"
#include "engine/run/run.h"
#include "test_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("shearlab_schedule_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  return dir.string();
}

Scene staged() {
  Scene s = testing::quickScene(120, 0.5, 0.05, 1.2);
  s.name = "staged";
  s.preshear_strain = 0.2;
  s.schedule = "0.6 J=0.03; 0.9 mu_p=1.0";
  return s;
}

std::vector<nlohmann::json> scheduleEvents(const std::string& folder) {
  std::vector<nlohmann::json> found;
  for (const auto& e : readObservableLog(folder + "/observables.jsonl").events)
    if (e.value("source", "") == "schedule") found.push_back(e);
  return found;
}

RunStart startIn(const std::string& name) {
  RunStart start;
  start.folder = scratch(name);
  start.threads = 1;
  return start;
}

// The staged scene run to its end in `start.folder`, final files written.
RunResult runToEnd(const RunStart& start, std::unique_ptr<Run>* keep = nullptr) {
  auto run = Run::create(staged(), start);
  while (!run->advance(1 << 20).done) {
  }
  RunResult r = run->finish();
  if (keep) *keep = std::move(run);
  return r;
}

TEST(Schedule, EditsApplyOnceAsTheStrainPassesThemAndTheSummaryJudgesTheLastStage) {
  const RunStart start = startIn("whole");
  std::unique_ptr<shearlab::Run> run;
  const RunResult result = runToEnd(start, &run);
  const auto events = scheduleEvents(start.folder);
  ASSERT_EQ(events.size(), 2u);
  const double strainPerStep = staged().gammaDot() * staged().dt();
  EXPECT_EQ(events[0].at("field"), "J");
  EXPECT_GE(events[0].at("strain").get<double>(), 0.6 - 1e-12);
  EXPECT_LT(events[0].at("strain").get<double>(), 0.6 + 1.01 * strainPerStep);
  EXPECT_EQ(events[1].at("new"), 1.0);
  EXPECT_EQ(run->scene().mu_p, 1.0);
  EXPECT_NEAR(run->scene().J, 0.03, 1e-15);
  EXPECT_GE(result.steady.startStrain, 0.9) << "the summary mixes in an earlier stage";
}

TEST(Schedule, AResumedOrRewoundRunAppliesEachEditOnce) {
  const RunStart start = startIn("resumed");
  {
    auto run = Run::create(staged(), start);
    run->keepRewindPoints(4, 0.25);
    while (run->simulation().phase() != Phase::Shear || run->simulation().strain() < 0.8)
      run->advance(50);
    run->rewind(1);  // strain 0.75: after the first edit, before the second
    EXPECT_NEAR(run->simulation().strain(), 0.75, 0.01);
    EXPECT_NEAR(run->scene().J, 0.03, 1e-15) << "the state rewound to keeps its edit";
    run->advance(200);
    run->checkpoint();
  }
  auto resumed = Run::resume(start.folder, false, 1);
  while (!resumed->advance(1 << 20).done) {
  }
  resumed->checkpoint();
  const auto events = scheduleEvents(start.folder);
  ASSERT_EQ(events.size(), 2u) << "an edit made twice, or lost";
  EXPECT_EQ(events[0].at("field"), "J");
  EXPECT_EQ(events[1].at("field"), "mu_p");
}

TEST(Schedule, AReplayReproducesAStagedRun) {
  const RunStart start = startIn("replayed");
  runToEnd(start);
  RunStart again = start;
  again.folder = scratch("replay");
  const ReplayReport r = replayRun(start.folder, again);
  EXPECT_FALSE(r.difference) << *r.difference;
  EXPECT_EQ(r.edits, 0u) << "the schedule's own edits are not applied twice";
  EXPECT_GT(r.samples, 10u);
}

TEST(Schedule, BadSchedulesAreRefusedNamingTheFieldAndTheEntry) {
  const Scene base = staged();
  for (const char* bad : {"0.5 N=200", "2 J=0.01", "0.6 J=0.03; 0.5 J=0.01", "x J=1", "0.6 J=-1",
                          "0.6 J", "0.6 nonsense=1", "0.6 J=0.1 extra"}) {
    try {
      sceneFromJson(nlohmann::json{{"schedule", bad}}, "test", base);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const PresetError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("'schedule'"), std::string::npos) << m;
      EXPECT_NE(m.find("'schedule' entry '"), std::string::npos) << m;
    }
  }
  const auto edits = parseSchedule(base);
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[1].field, "mu_p");
  EXPECT_EQ(edits[1].value, 1.0);
}

}  // namespace
}  // namespace shearlab
