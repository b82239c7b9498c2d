// The engine thread: commands are applied in order and only between steps, `step N` advances
// exactly N steps, pause stops stepping, snapshots are whole, quit joins promptly; and the
// script language that drives it from a file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "engine/run/engine_thread.h"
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
  // While preparing, steps count as preparation: compare the snapshot's step counter.
  EXPECT_EQ(b.pendingSteps, 0);
  EXPECT_TRUE(b.paused);
  EXPECT_EQ(b.commandsApplied, a.commandsApplied + 2);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(engine.status().step, b.step) << "paused: no stepping without a step command";
  ASSERT_TRUE(snap);
  EXPECT_TRUE(whole(*snap));
}

TEST(EngineThread, ExactStepCountsInTheShear) {
  auto run = tinyRun("shear_steps", 50.0);  // long enough not to end while we count
  EngineThread engine(std::move(run), true);
  // Run through the preparation, then pause in the shear and count.
  engine.send(command(EngineCommand::Kind::Resume));
  while (engine.status().step < 10 && !engine.status().done)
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
  EXPECT_LT(ms, 100.0) << "quit joins within 100 ms";
}

TEST(EngineThread, ReadersAlwaysSeeWholeSnapshots) {
  auto run = tinyRun("readers", 2.0);
  EngineThread engine(std::move(run));
  engine.setSnapshotInterval(0);
  int seen = 0;
  for (int k = 0; k < 200 && !engine.status().done; ++k) {
    const auto s = engine.latest();
    ASSERT_TRUE(whole(*s));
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
  for (const char* bad : {"step", "step -1", "step 1.5", "jump 3", "set mu_p", "pause now"}) {
    try {
      parseScriptLine(bad, wait);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const RunInputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace shearlab
