// The cell list finds exactly the pairs a brute-force search finds, in random periodic
// configurations, and contact state survives rebuilds (with the particle reordering); a rebuild
// leaves slack after the arrays the step streams through, and growing the disks stays cheap.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "engine/physics/array_slack.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/rng.h"
#include "pair_sets.h"

namespace shearlab {
namespace {

State randomState(size_t n, double Lx, double H, uint64_t seed, double rMin, double rMax) {
  State s;
  s.Lx = Lx;
  Rng rng(seed);
  s.p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.p.x[i] = rng.uniform(0, Lx);
    s.p.y[i] = rng.uniform(0, H);
    s.p.R[i] = rng.uniform(rMin, rMax);
    s.p.id[i] = static_cast<int32_t>(i);
    const double u = rng.uniform();
    s.p.kind[i] = static_cast<uint8_t>(u < 0.1   ? Kind::BottomWall
                                       : u < 0.2 ? Kind::TopWall
                                                 : Kind::Free);
  }
  return s;
}

TEST(NeighborList, EqualsBruteForceOnRandomPeriodicConfigurations) {
  struct Case {
    size_t n;
    double Lx, H, rMin, rMax, skin;
  };
  const Case cases[] = {{500, 20, 20, 0.4, 0.6, 0.3},
                        {800, 12.5, 40, 0.4, 0.6, 0.1},
                        {300, 3.1, 60, 0.4, 0.6, 0.3},   // fewer than three cell columns
                        {600, 25, 25, 0.25, 0.75, 0.5},  // 1:3 size ratio
                        {50, 7, 7, 0.4, 0.6, 1.0}};
  uint64_t seed = 1;
  for (const auto& c : cases) {
    State s = randomState(c.n, c.Lx, c.H, seed++, c.rMin, c.rMax);
    NeighborList nl;
    nl.rebuild(s, c.skin, true);
    const auto got = listedIdPairs(s, nl);
    EXPECT_EQ(got.size(), nl.pairCount()) << "a pair is listed twice";
    EXPECT_EQ(got, bruteIdPairs(s, c.skin)) << "n=" << c.n << " Lx=" << c.Lx;
  }
}

// The slack keeps one array's end a page away from the next allocation (array_slack.h).
TEST(NeighborList, ARebuildLeavesAPageAfterEachStreamedArray) {
  State s = randomState(700, 18, 30, 5, 0.4, 0.6);
  NeighborList nl;
  nl.rebuild(s, 0.3, true);
  auto roomAfter = [](const auto& a) { return (a.capacity() - a.size()) * sizeof(a[0]); };
  const Particles& p = s.p;
  const NeighborList& l = nl;
  for (const std::vector<double>* a : {&p.x, &p.y, &p.R, &p.vx, &p.vy, &p.w, &p.fx, &p.fy, &p.tq,
                                       &l.carryX, &l.carryY, &l.carryT, &l.x0, &l.y0, &l.xi})
    EXPECT_GE(roomAfter(*a), kArraySlackBytes);
  EXPECT_GE(roomAfter(p.kind), kArraySlackBytes);
  EXPECT_GE(roomAfter(l.start), kArraySlackBytes);
  EXPECT_GE(roomAfter(l.split), kArraySlackBytes);
}

// Preparation adds disks one at a time: the arrays must grow geometrically, not be copied
// whole at every disk (an exact reserve per resize did that).
TEST(Particles, GrowingOneDiskAtATimeReallocatesRarely) {
  Particles p;
  int moves = 0;
  const double* last = nullptr;
  for (size_t n = 1; n <= 20000; ++n) {
    p.resize(n);
    if (p.x.data() != last) ++moves, last = p.x.data();
  }
  EXPECT_LT(moves, 40);  // geometric growth: ~log2(20000) = 15
}

TEST(NeighborList, PairsPointForwardAndStayInsideTheirStrip) {
  State s = randomState(700, 18, 30, 11, 0.4, 0.6);
  NeighborList nl;
  nl.rebuild(s, 0.3, false);
  // Each pair's partner comes later and lies in the owner's cell row or the next one: the
  // property that lets even and odd rows run in parallel without write conflicts.
  for (size_t r = 0; r < nl.rows(); ++r)
    for (int32_t i = nl.rowStart[r]; i < nl.rowStart[r + 1]; ++i)
      for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        const int32_t j = nl.pairs[k].partner;
        EXPECT_GT(j, i);
        const int32_t rowEnd = nl.rowStart[std::min(r + 2, nl.rows())];
        EXPECT_LT(j, rowEnd);
      }
}

TEST(NeighborList, ContactStateSurvivesRebuildAndReordering) {
  State s = randomState(400, 15, 15, 5, 0.4, 0.6);
  NeighborList nl;
  nl.rebuild(s, 0.3, true);
  // Give every listed pair a distinctive state keyed by its ids, with the normal pointing from
  // the lower id to the higher one.
  auto key = [](int32_t a, int32_t b) { return 1.0 + std::min(a, b) * 1000.0 + std::max(a, b); };
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int32_t a = s.p.id[i], b = s.p.id[nl.pairs[k].partner];
      nl.pairs[k].fn = key(a, b);
      nl.xi[k] = -key(a, b);
      nl.pairs[k].nx = a < b ? 1.0 : -1.0;
      nl.pairs[k].ny = 0.0;
    }
  // Shuffle the geometry slightly so cells and order change, then rebuild.
  Rng rng(9);
  for (size_t i = 0; i < s.p.size(); ++i) s.p.x[i] += rng.uniform(-0.05, 0.05);
  std::reverse(s.p.x.begin(), s.p.x.begin());  // order is changed by the rebuild's sort
  nl.rebuild(s, 0.3, true);
  size_t carried = 0;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      if (nl.pairs[k].fn == 0) continue;
      const int32_t a = s.p.id[i], b = s.p.id[nl.pairs[k].partner];
      ++carried;
      EXPECT_EQ(nl.pairs[k].fn, key(a, b));
      EXPECT_EQ(nl.xi[k], -key(a, b));
      EXPECT_EQ(nl.pairs[k].nx, a < b ? 1.0 : -1.0) << "normal must turn with the owner";
    }
  EXPECT_GT(carried, 100u);
}

}  // namespace
}  // namespace shearlab
