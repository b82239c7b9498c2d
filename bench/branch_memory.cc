// Why a small system's step is cheaper per disk: the force pass's branches (does a pair touch,
// did it slide) follow the contact network, which persists from step to step, and up to
// ~10,000 pairs the branch predictor learns the whole pattern. BM_ContactForces times one
// force pass over the same frozen sheared state again and again (the pattern repeats
// exactly), or cycling through eight copies whose disks are jittered by `jitter` diameters
// (1e-3: about Delta, so some contacts open or close and no pattern repeats within eight
// passes). Args: N, jitter in 1e-4 D, threads (each thread's core then holds only its own
// rows' pattern), pass (0: the per-disk kernel, 1: the listed one, contacts.h PairPass). See
// docs/benchmarks.md "Cost against system size".
#include <benchmark/benchmark.h>

#include <random>

#include "bench_states.h"
#include "engine/physics/contacts.h"
#include "engine/physics/thread_team.h"

namespace shearlab::bench {
namespace {

void BM_ContactForces(benchmark::State& state) {
  const int64_t N = state.range(0);
  const double jitter = 1e-4 * static_cast<double>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const PairPass pairPass = state.range(3) == 0 ? PairPass::PerDisk : PairPass::Listed;
  auto sim = shearedState(N, 0.5, 1);
  State s = sim->state();
  NeighborList nl = sim->neighbors();
  const ContactLaw law = sim->contactLaw();
  constexpr int kCopies = 8;
  std::vector<std::vector<double>> xs(kCopies, s.p.x), ys(kCopies, s.p.y);
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss(0.0, jitter);
  for (int c = 1; c < kCopies; ++c)
    for (size_t i = 0; i < s.p.size(); ++i)
      if (jitter > 0 && s.p.isFree(i)) xs[c][i] += gauss(rng), ys[c][i] += gauss(rng);
  const std::vector<PairState> pairs = nl.pairs;
  const std::vector<double> xi = nl.xi;
  int64_t pass = 0;
  for (auto _ : state) {
    state.PauseTiming();  // the same start every pass: positions, and the contacts' history
    const int c = static_cast<int>(pass++ % kCopies);
    std::copy(xs[c].begin(), xs[c].end(), s.p.x.begin());
    std::copy(ys[c].begin(), ys[c].end(), s.p.y.begin());
    std::copy(pairs.begin(), pairs.end(), nl.pairs.begin());
    std::copy(xi.begin(), xi.end(), nl.xi.begin());
    // The listed kernel makes its near pairs afresh every pass, as on a step that lists them
    // (a step keeps them for several: BM_SizeScaling); the pairs' state was restored behind
    // the list's back anyway.
    nl.near.clear();
    ThreadTeam::run(threads, [](int, int) {});  // the workers awake, as between steps
    state.ResumeTiming();
    ContactPower power;
    computeContactForces(s, nl, law, sim->dt(), true, power, threads, nullptr, pairPass);
    benchmark::DoNotOptimize(power);
  }
  state.counters["ns_per_grain"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(s.p.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ContactForces)
    ->ArgsProduct({{1000, 4000, 16000, 32000, 64000}, {0, 10}, {1, 2}, {0, 1}})
    ->ArgNames({"N", "jitter_1e-4", "threads", "pass"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace shearlab::bench
