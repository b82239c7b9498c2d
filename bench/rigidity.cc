// The pebble game (engine/analysis/rigidity.h) on the benchmark's sheared states: contact list
// from the neighbour list, pruning, the game and the rigid-cluster decomposition, one thread.
// Target (issue 9): under 50 ms at N = 10,000. See docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "bench_states.h"
#include "engine/analysis/rigidity.h"

namespace shearlab::bench {
namespace {

// Args: N, friction (0: the (2,3) game at mu_p = 0; 1: the (3,3) game at mu_p = 0.5).
void BM_PebbleGame(benchmark::State& state) {
  const int64_t N = state.range(0);
  const bool friction = state.range(1) != 0;
  auto sim = shearedState(N, friction ? 0.5 : 0.0, 1);
  RigidityResult r;
  for (auto _ : state) {
    r = analyseRigidity(rigidityInput(sim->state(), sim->neighbors(), friction));
    benchmark::DoNotOptimize(r.independent);
  }
  int64_t contacts = 0, sliding = 0;
  for (const auto& ps : sim->neighbors().pairs)
    if (ps.fn > 0) ++contacts, sliding += ps.sliding;
  state.counters["contacts"] = double(contacts);
  state.counters["sliding"] = double(sliding);
  state.counters["bodies"] = double(r.bodies);
  state.counters["redundant_bars"] = double(r.redundantBars);
  state.counters["floppy_modes"] = double(r.floppyModes);
  state.counters["clusters_ge3"] = double(r.clustersWithAtLeast(3));
  state.counters["largest_share"] = r.largestShare();
}
BENCHMARK(BM_PebbleGame)
    ->Args({10000, 1})
    ->Args({10000, 0})
    ->Args({1000, 1})
    ->ArgNames({"N", "friction"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The rigid extreme the sheared states do not reach: a 100 x 100 patch of a triangular lattice,
// every contact rolling (or, at friction 0, the (2,3) game), one cluster of all 10,000 disks and
// many redundant bars, so every search runs through the whole network. Args: friction.
void BM_PebbleGameRigidLattice(benchmark::State& state) {
  const bool friction = state.range(0) != 0;
  const int side = 100;
  RigidityGraph g;
  g.pebbles = friction ? 3 : 2;
  g.bodies = side * side;
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      const int bars = friction ? 2 : 1, id = r * side + c;
      if (c + 1 < side) g.edges.push_back({id, id + 1, bars});
      if (r + 1 < side) g.edges.push_back({id, id + side, bars});
      if (r + 1 < side && c + 1 < side) g.edges.push_back({id, id + side + 1, bars});
    }
  PebbleGameResult r;
  for (auto _ : state) {
    r = playPebbleGame(g);
    benchmark::DoNotOptimize(r.independent);
  }
  state.counters["clusters"] = double(r.clusters.size());
  state.counters["redundant_bars"] = double(r.redundant);
}
BENCHMARK(BM_PebbleGameRigidLattice)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("friction")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shearlab::bench
