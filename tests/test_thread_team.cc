// The engine's thread team: every member runs once per run, sync() orders what each wrote
// before it against what the others read after it; teams of changing size, runs nested in a
// body (on one thread) and teams of two calling threads at once each keep their own members.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "engine/physics/thread_team.h"

namespace shearlab {
namespace {

// Each member writes its slot, syncs, then checks everyone's slot: a barrier that let a
// member through early would read a stale round.
int roundsSeenWrong(int threads, int rounds) {
  std::vector<int> slot(threads, -1);
  std::atomic<int> wrong{0};
  for (int round = 0; round < rounds; ++round) {
    std::vector<int> ran(threads, 0);
    ThreadTeam::run(threads, [&](int t, int T) {
      if (T != threads) wrong.fetch_add(1);
      ++ran[t];
      slot[t] = round;
      ThreadTeam::sync();
      for (int k = 0; k < T; ++k)
        if (slot[k] != round) wrong.fetch_add(1);
      ThreadTeam::sync();  // nobody writes the next round's slot while another still reads
    });
    for (int t = 0; t < threads; ++t)
      if (ran[t] != 1) wrong.fetch_add(1);
  }
  return wrong.load();
}

TEST(ThreadTeam, EveryMemberRunsOnceAndSyncOrdersTheirWrites) {
  for (int threads : {1, 2, 3, 4, 2, 1, 3})  // the team is resized between runs
    EXPECT_EQ(roundsSeenWrong(threads, 2000), 0) << threads << " threads";
}

TEST(ThreadTeam, AOneThreadRunInsideATeamRunsOnItsCaller) {
  std::vector<int> inner(2, 0);
  ThreadTeam::run(2, [&](int t, int) {
    ThreadTeam::run(1, [&](int u, int U) { inner[t] += (u == 0 && U == 1) ? 1 : 100; });
    ThreadTeam::sync();  // still the outer team's barrier after the inner run
  });
  EXPECT_EQ(inner[0], 1);
  EXPECT_EQ(inner[1], 1);
}

TEST(ThreadTeam, ARunOfTwoInsideATeamTakesOneThreadAndTheTeamGoesOn) {
  std::vector<int> slot(2, -1), inner(2, 0);
  bool stale = false;
  for (int round = 0; round < 200; ++round) {
    ThreadTeam::run(2, [&](int t, int) {
      ThreadTeam::run(2, [&](int u, int U) { inner[t] += (u == 0 && U == 1) ? 1 : 100; });
      slot[t] = round;
      ThreadTeam::sync();  // the outer barrier, on both members, after the nested run
      if (slot[1 - t] != round) stale = true;
      ThreadTeam::sync();
    });
  }
  EXPECT_FALSE(stale);
  EXPECT_EQ(inner[0], 200);
  EXPECT_EQ(inner[1], 200);
  EXPECT_EQ(roundsSeenWrong(2, 100), 0) << "the team works after nested runs";
}

TEST(ThreadTeam, TwoCallingThreadsHaveTeamsOfTheirOwn) {
  std::atomic<int> wrong{0};
  auto drive = [&] { wrong.fetch_add(roundsSeenWrong(2, 3000)); };
  std::thread a(drive), b(drive);
  a.join();
  b.join();
  EXPECT_EQ(wrong.load(), 0);
}

}  // namespace
}  // namespace shearlab
