// The engine thread: commands are applied in order and only between steps, `step N` advances
// exactly N steps, pause stops stepping, snapshots are whole, quit joins promptly; and the
// script language that drives it from a file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "engine/run/engine_thread.h"
#include "engine/run/replay.h"
#include "test_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<shearlab::Run> tinyRun(const std::string& name, double strain = 0.6) {
  const fs::path dir =
      fs::temp_directory_path() / ("shearlab_engine_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  Scene s = testing::quickScene(120, 0.5, 0.05, strain);
  s.name = "tiny";
  RunStart start;
  start.folder = dir.string();
  start.threads = 1;
  return Run::create(s, start);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

EngineCommand command(EngineCommand::Kind k, int64_t steps = 0) {
  EngineCommand c;
  c.kind = k;
  c.steps = steps;
  return c;
}

// A snapshot is whole if its arrays agree in length and every contact names existing disks.
bool whole(const Snapshot& s) {
  const size_t n = s.x.size();
  for (const auto* a : {&s.y, &s.R, &s.vx, &s.vy, &s.w, &s.theta})
    if (a->size() != n) return false;
  if (s.kind.size() != n) return false;
  for (const auto& c : s.contacts)
    if (c.i < 0 || c.j < 0 || static_cast<size_t>(c.i) >= n || static_cast<size_t>(c.j) >= n)
      return false;
  return true;
}

TEST(EngineThread, StepNWhilePausedAdvancesExactlyNSteps) {
  auto run = tinyRun("stepN");
  EngineThread engine(std::move(run), /*startPaused=*/true);
  engine.waitIdle();
  engine.send(command(EngineCommand::Kind::Step, 5));
  engine.waitIdle();
  const EngineStatus a = engine.status();
  engine.send(command(EngineCommand::Kind::Step, 5));
  engine.send(command(EngineCommand::Kind::Step, 3));
  engine.waitIdle();
  const EngineStatus b = engine.status();
  const auto snap = engine.latest();
  // While preparing, steps count as preparation steps.
  EXPECT_EQ(b.pendingSteps, 0);
  EXPECT_TRUE(b.paused);
  EXPECT_EQ(b.commandsApplied, a.commandsApplied + 2);
  EXPECT_EQ(a.prepSteps, 5);
  EXPECT_EQ(b.prepSteps, 13);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(engine.status().prepSteps, b.prepSteps) << "paused: no stepping without a step command";
  ASSERT_TRUE(snap);
  EXPECT_TRUE(whole(*snap));
}

// Batches smaller than a step command (a slow machine sizes them down to one step) must still
// add up to exactly the steps asked for (the state's step counter also counts preparation steps).
TEST(EngineThread, StepNIsExactWhateverTheBatchSize) {
  EngineOptions one;
  one.maxBatch = 2;
  EngineThread engine(tinyRun("stepN_batches"), /*startPaused=*/true, one);
  engine.waitIdle();
  engine.send(command(EngineCommand::Kind::Step, 5));
  engine.waitIdle();
  EXPECT_EQ(engine.status().prepSteps, 5);
  engine.send(command(EngineCommand::Kind::Step, 5));
  engine.send(command(EngineCommand::Kind::Step, 3));
  engine.waitIdle();
  EXPECT_EQ(engine.status().prepSteps, 13);
  EXPECT_EQ(engine.status().pendingSteps, 0);
}

TEST(EngineThread, ExactStepCountsInTheShear) {
  auto run = tinyRun("shear_steps", 50.0);  // long enough not to end while we count
  EngineThread engine(std::move(run), true);
  // Run through the preparation, then pause in the shear and count.
  engine.send(command(EngineCommand::Kind::Resume));
  while ((engine.status().phase != Phase::Shear || engine.status().step < 10) &&
         !engine.status().done)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  engine.send(command(EngineCommand::Kind::Pause));
  engine.waitIdle();
  const int64_t before = engine.status().step;
  engine.send(command(EngineCommand::Kind::Step, 7));
  engine.waitIdle();
  EXPECT_EQ(engine.status().step, before + 7);
  EXPECT_EQ(engine.latest()->step, before + 7) << "the snapshot after a step command is current";
}

TEST(EngineThread, EditsAreAppliedBetweenStepsInOrderAndRefusalsAreReported) {
  auto run = tinyRun("edits");
  EngineThread engine(std::move(run), true);
  EngineCommand bad;
  bad.kind = EngineCommand::Kind::Set;
  bad.field = "mu_p";
  bad.value = -1.0;
  engine.send(bad);
  EngineCommand a = bad, b = bad;
  a.value = 1.0;
  b.value = 2.0;
  engine.send(a);
  engine.send(b);
  engine.waitIdle();
  const EngineStatus st = engine.status();
  EXPECT_NE(st.lastError.find("mu_p"), std::string::npos) << st.lastError;
  EXPECT_EQ(engine.latest()->mu_p, 0.0) << "friction is off while the disks are prepared";
  engine.send(command(EngineCommand::Kind::Resume));
  while (!engine.status().done && !engine.status().failure)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(engine.status().failure) << *engine.status().failure;
  EXPECT_EQ(engine.latest()->mu_p, 2.0) << "the last of two edits wins";
}

TEST(EngineThread, QuitJoinsPromptlyWhileRunningFlatOut) {
  auto run = tinyRun("quit", 50.0);
  auto engine = std::make_unique<EngineThread>(std::move(run));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto t0 = std::chrono::steady_clock::now();
  engine->quit();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // The run has minutes of stepping left; quit must stop between two batches, not wait for the
  // end. 2 s, not the ~1 ms it takes on an idle machine: shared CI machines deschedule threads.
  EXPECT_LT(ms, 2000.0) << "quit joins between two batches";
}

TEST(EngineThread, ReadersAlwaysSeeWholeSnapshots) {
  auto run = tinyRun("readers", 2.0);
  EngineThread engine(std::move(run));
  engine.setSnapshotInterval(0);
  int seen = 0;
  for (int k = 0; k < 200 && !engine.status().done; ++k) {
    const auto s = engine.latest();
    ASSERT_TRUE(whole(*s));
    ASSERT_EQ(s->checksum, snapshotChecksum(*s)) << "a snapshot changed after it was published";
    ++seen;
  }
  EXPECT_GT(seen, 0);
}

TEST(Script, LinesParseIntoCommandsAndBadLinesAreNamed) {
  double wait = 0;
  EXPECT_FALSE(parseScriptLine("   # a comment", wait));
  auto c = parseScriptLine("step 5  # five", wait);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, EngineCommand::Kind::Step);
  EXPECT_EQ(c->steps, 5);
  c = parseScriptLine("set mu_p 1.0", wait);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->field, "mu_p");
  EXPECT_EQ(c->value, 1.0);
  EXPECT_EQ(c->source, "script");
  EXPECT_FALSE(parseScriptLine("wait 0.5", wait));
  EXPECT_EQ(wait, 0.5);
  c = parseScriptLine("rewind 2", wait);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, EngineCommand::Kind::Rewind);
  EXPECT_EQ(c->steps, 2);
  c = parseScriptLine("branch runs/b", wait);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, EngineCommand::Kind::Branch);
  EXPECT_EQ(c->path, "runs/b");
  c = parseScriptLine("keep 4 0.25", wait);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->steps, 4);
  EXPECT_EQ(c->value, 0.25);
  for (const char* bad : {"step", "step -1", "step 1.5", "jump 3", "set mu_p", "pause now",
                          "rewind", "branch", "keep 3 0", "load", "reset now"}) {
    try {
      parseScriptLine(bad, wait);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const RunInputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

EngineCommand setCommand(const std::string& field, nlohmann::json value) {
  EngineCommand c = command(EngineCommand::Kind::Set);
  c.field = field;
  c.value = std::move(value);
  return c;
}

// Paused in the shear, a few steps past strain 0.
void stepIntoShear(EngineThread& engine) {
  engine.send(command(EngineCommand::Kind::Resume));
  while ((engine.status().phase != Phase::Shear || engine.status().step < 5) &&
         !engine.status().done && !engine.status().failure)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  engine.send(command(EngineCommand::Kind::Pause));
  engine.waitIdle();
  ASSERT_FALSE(engine.status().failure) << *engine.status().failure;
}

void stepEditStep(EngineThread& engine) {
  engine.send(command(EngineCommand::Kind::Step, 40));
  engine.send(setCommand("mu_p", 1.0));
  engine.send(command(EngineCommand::Kind::Step, 30));
  engine.waitIdle();
}

TEST(EngineThread, RewindThenTheSameCommandsGiveTheSameStateBitForBit) {
  auto run = tinyRun("rewind", 50.0);
  const std::string folder = run->folder();
  EngineThread engine(std::move(run), true);
  stepIntoShear(engine);
  EngineCommand keep = command(EngineCommand::Kind::KeepRewind, 3);
  keep.value = 1000.0;  // the next point: here (strain 0's may stay)
  engine.send(keep);
  engine.waitIdle();
  ASSERT_FALSE(engine.status().rewindPoints.empty());
  const int64_t pointStep = engine.status().rewindPoints.back().step;
  EXPECT_EQ(pointStep, engine.status().step);

  stepEditStep(engine);
  const std::vector<char> first = engine.savedStateForTests();
  EXPECT_EQ(engine.status().step, pointStep + 70);
  engine.send(command(EngineCommand::Kind::Rewind, 1));
  engine.waitIdle();
  EXPECT_EQ(engine.status().step, pointStep);
  EXPECT_EQ(engine.latest()->mu_p, 0.5) << "the parameters come back with the state";
  stepEditStep(engine);
  EXPECT_TRUE(engine.savedStateForTests() == first) << "the replay differs from the first pass";
  EXPECT_TRUE(engine.status().lastError.empty()) << engine.status().lastError;

  engine.send(command(EngineCommand::Kind::Checkpoint));
  engine.waitIdle();
  const LogContents log = readObservableLog(folder + "/observables.jsonl");
  ASSERT_EQ(log.events.size(), 2u) << "the first pass's edit was cut off with its samples";
  EXPECT_EQ(log.events[0].at("event"), "rewind");
  EXPECT_EQ(log.events[0].at("step"), pointStep);
  EXPECT_EQ(log.events[1].at("event"), "set");
  for (size_t k = 1; k < log.samples.size(); ++k)
    EXPECT_GT(log.samples[k].step, log.samples[k - 1].step) << "samples in order, no repeats";
  engine.quit();
  EXPECT_NO_THROW(Run::resume(folder, false, 1)) << "a rewound run resumes";
}

TEST(EngineThread, AnEditSentAfterStepNIsAppliedAfterTheNthStep) {
  auto run = tinyRun("edit_after_steps", 50.0);
  const std::string folder = run->folder();
  EngineThread engine(std::move(run), true);
  stepIntoShear(engine);
  const int64_t start = engine.status().step;
  engine.send(command(EngineCommand::Kind::Step, 123));  // no wait in between
  engine.send(setCommand("mu_p", 0.9));
  engine.send(command(EngineCommand::Kind::Step, 7));
  engine.send(command(EngineCommand::Kind::Checkpoint));
  engine.waitIdle();
  EXPECT_EQ(engine.status().step, start + 130);
  const LogContents log = readObservableLog(folder + "/observables.jsonl");
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_EQ(log.events[0].at("step"), start + 123);
}

TEST(EngineThread, BranchContinuesInANewFolderWhoseHeaderNamesItsParent) {
  auto run = tinyRun("branch_parent", 50.0);
  const std::string parent = run->folder();
  const std::string child = parent + "_child";
  fs::remove_all(child);
  EngineThread engine(std::move(run), true);
  stepIntoShear(engine);
  engine.send(command(EngineCommand::Kind::Step, 20));
  engine.waitIdle();
  const EngineStatus before = engine.status();
  EngineCommand branch = command(EngineCommand::Kind::Branch);
  branch.path = child;
  engine.send(branch);
  engine.send(setCommand("mu_p", 2.0));
  engine.send(command(EngineCommand::Kind::Step, 20));
  engine.waitIdle();
  const EngineStatus after = engine.status();
  EXPECT_TRUE(after.lastError.empty()) << after.lastError;
  EXPECT_EQ(after.folder, child);
  EXPECT_EQ(after.runGeneration, before.runGeneration + 1);
  EXPECT_EQ(after.step, before.step + 20) << "the branch continues the state, not a new start";
  engine.send(command(EngineCommand::Kind::Checkpoint));
  engine.waitIdle();
  const LogContents log = readObservableLog(child + "/observables.jsonl");
  EXPECT_EQ(log.header.at("parent").at("run"), fs::absolute(parent).lexically_normal().string());
  EXPECT_EQ(log.header.at("parent").at("step"), before.step);
  ASSERT_EQ(log.events.size(), 2u);
  EXPECT_EQ(log.events[0].at("event"), "branch");
  EXPECT_EQ(log.events[1].at("new"), 2.0);
  const LogContents parentLog = readObservableLog(parent + "/observables.jsonl");
  EXPECT_TRUE(parentLog.events.empty()) << "the branch's edit stays out of the parent's log";
  EXPECT_GE(log.samples.size(), parentLog.samples.size()) << "the branch holds the history";
  engine.quit();
  EXPECT_NO_THROW(Run::resume(child, false, 1));
  EXPECT_NO_THROW(Run::resume(parent, false, 1));
}

TEST(EngineThread, FieldsThatNeedARebuildWaitForReset) {
  auto run = tinyRun("rebuild");
  const std::string folder = run->folder();
  EngineThread engine(std::move(run), true);
  engine.send(setCommand("N", 60));
  engine.waitIdle();
  EngineStatus st = engine.status();
  EXPECT_TRUE(st.lastError.empty()) << st.lastError;
  ASSERT_EQ(st.waitingForReset, std::vector<std::string>{"N"});
  EXPECT_EQ(st.scene->N, 120) << "the running scene keeps its disks";
  engine.send(setCommand("N", -3));
  engine.waitIdle();
  EXPECT_NE(engine.status().lastError.find("'N'"), std::string::npos)
      << "checked at once: " << engine.status().lastError;
  engine.send(command(EngineCommand::Kind::Reset));
  engine.waitIdle();
  st = engine.status();
  EXPECT_TRUE(st.waitingForReset.empty());
  EXPECT_EQ(st.scene->N, 60);
  EXPECT_EQ(st.folder, (fs::path(folder).parent_path() / "tiny").string());
  EXPECT_TRUE(fs::exists(st.folder + "/observables.jsonl"));
  EXPECT_TRUE(fs::exists(folder + "/checkpoint.bin")) << "the old run stays resumable";
}

TEST(Replay, AWindowSessionsLogReplaysHeadlessSampleForSampleAndATamperedOneDoesNot) {
  auto run = tinyRun("replay_source", 50.0);
  const std::string folder = run->folder();
  {
    EngineThread engine(std::move(run), true);
    engine.send(command(EngineCommand::Kind::Step, 300));  // an edit during the preparation
    engine.send(setCommand("mu_p", 0.8));
    engine.waitIdle();
    stepIntoShear(engine);
    engine.send(command(EngineCommand::Kind::Step, 2000));
    engine.send(setCommand("J", 0.03));
    engine.send(command(EngineCommand::Kind::Step, 3000));
    engine.send(command(EngineCommand::Kind::Checkpoint));
    engine.waitIdle();
  }
  RunStart start;
  start.folder = folder + "_replay";
  start.force = true;
  start.threads = 1;
  const ReplayReport same = replayRun(folder, start);
  EXPECT_FALSE(same.difference) << *same.difference;
  EXPECT_EQ(same.edits, 2u);
  EXPECT_GT(same.samples, 5u);

  // The J edit said to be 0.031: the samples after it cannot match.
  const std::string path = folder + "/observables.jsonl";
  std::string text = slurp(path);
  const size_t at = text.find("\"new\":0.03");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "\"new\":0.031");
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  const ReplayReport tampered = replayRun(folder, start);
  ASSERT_TRUE(tampered.difference);
  EXPECT_NE(tampered.difference->find("differs"), std::string::npos) << *tampered.difference;
}

}  // namespace
}  // namespace shearlab
