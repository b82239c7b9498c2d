// Walls or Lees-Edwards: the cost per particle-step of each boundary module on a sheared
// 4,000-disk state at mu_p = 0.5, J = 0.01, one thread (docs/benchmarks.md, module pricing).
// The Lees-Edwards step adds the seam-force sum and the image terms of seam pairs only.
#include <benchmark/benchmark.h>

#include "bench_states.h"

namespace shearlab::bench {
namespace {

void BM_BoundaryModule(benchmark::State& state) {
  auto sim = state.range(0) == 0 ? shearedState(4000, 0.5, 1) : shearedBulkState(4000, 0.5, 1);
  const double grains = static_cast<double>(sim->state().p.size());
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BoundaryModule)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("lees_edwards")
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace shearlab::bench
