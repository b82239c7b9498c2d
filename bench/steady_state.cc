// The steady-state criterion on a long log: its cost per call, which until_steady pays every
// error block and the window twice a second (was a timed unit test; timing belongs here).
#include <benchmark/benchmark.h>

#include <random>

#include "engine/analysis/steady_state.h"

namespace shearlab {
namespace {

// A run of `samples` samples, 20 per strain, whose phi and mu drift: every candidate window
// start is examined (the worst case).
std::vector<Sample> driftingRun(size_t samples) {
  std::mt19937 rng(19);
  std::normal_distribution<double> noise(0, 0.002);
  std::vector<Sample> s(samples);
  for (size_t k = 0; k < samples; ++k) {
    Sample& x = s[k];
    x.step = static_cast<int64_t>(k + 1) * 100;
    x.strain = 0.05 * double(k + 1);
    x.phi = 0.80 + 0.0002 * x.strain + noise(rng);
    x.mu = 0.4 + 0.0001 * x.strain + noise(rng);
    x.H = 30 + noise(rng);
    x.p = x.p_bottom = 1 + noise(rng);
    x.sigma = x.sigma_bottom = x.mu * x.p;
    x.gamma_dot = 0.01;
    x.Omega = 900;
    x.J = 0.01;
    x.P_ext = x.D_visc = 1;
  }
  return s;
}

void BM_SteadyStateAnalysis(benchmark::State& state) {
  const auto samples = driftingRun(static_cast<size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(analyseSteadyState(samples, 2.0, 1.0));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SteadyStateAnalysis)->Arg(1000)->Arg(5000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shearlab
