// Throughput of the engine: particle-steps per second of the overdamped explicit shear step
// (forces, walls, integration, neighbour rebuilds when due), and what each accuracy knob and
// module (friction, the inertial integrator) costs. Report medians of repetitions; see
// docs/benchmarks.md for results.
#include <benchmark/benchmark.h>

#include "bench_states.h"

namespace shearlab::bench {
namespace {

// Full shear step. Args: N, threads, friction (0/1).
void BM_ShearStep(benchmark::State& state) {
  const int64_t N = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const double mu = state.range(2) ? 0.5 : 0.0;
  auto sim = shearedState(N, mu, threads);
  const double grains = static_cast<double>(sim->state().p.size());
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["grains"] = grains;
  state.counters["pairs_per_grain"] = static_cast<double>(sim->neighbors().pairCount()) / grains;
}

void ShearArgs(benchmark::internal::Benchmark* b) {
  for (int64_t N : {1000, 4000, 16000, 64000})
    for (int threads : {1, 2})
      for (int friction : {1, 0}) b->Args({N, threads, friction});
}
BENCHMARK(BM_ShearStep)
    ->Apply(ShearArgs)
    ->ArgNames({"N", "threads", "friction"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Cost per particle-step against system size at a fixed gap (aspect = N / 1000), so that the
// local structure and the wall fraction are the same at every N: what changes is only how
// much memory the step streams through. Frictional, one thread. Every size runs the same
// steps from its prepared state (a fixed iteration count): timed for as long as it takes,
// 1,000 disks would shear on for 100 times the strain of 64,000 and dilate (2.01 pairs per
// grain at the start, 1.82 after 180,000 steps), so the sizes would be priced in different
// states.
void BM_SizeScaling(benchmark::State& state) {
  const int64_t N = state.range(0);
  auto sim = shearedState(N, 0.5, 1, static_cast<double>(N) / 1000.0);
  const double grains = static_cast<double>(sim->state().p.size());
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["pairs_per_grain"] = static_cast<double>(sim->neighbors().pairCount()) / grains;
  // The listed kernel's near pairs (near_pairs.h): how often they were listed, and how many
  // there are for each touching pair.
  double listings = 0, near = 0, touching = 0;
  for (const NearPairs& np : sim->neighbors().near)
    listings += static_cast<double>(np.listings), near += static_cast<double>(np.pairs.size());
  for (const PairState& pk : sim->neighbors().pairs) touching += pk.fn > 0;
  state.counters["near_listings_per_step"] = listings / static_cast<double>(state.iterations());
  state.counters["near_per_touching"] = touching > 0 ? near / touching : 0.0;
}
BENCHMARK(BM_SizeScaling)
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->Arg(64000)
    ->ArgName("N")
    ->Iterations(3000)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// The saving of switching friction off on the very same configuration: the frictional state
// stepped with mu_p = 0.5 and with mu_p = 0 (no tangential springs, no torques).
void BM_FrictionModule(benchmark::State& state) {
  const int64_t N = state.range(0);
  auto sim = shearedState(N, 0.5, 1);
  if (state.range(1) == 0) {
    Scene off = sim->scene();
    off.mu_p = 0;
    sim->changeParameters(off);
  }
  const double grains = static_cast<double>(sim->state().p.size());
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrictionModule)
    ->ArgsProduct({{4000}, {1, 0}})
    ->ArgNames({"N", "friction"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// The inertial module priced against the overdamped step on the very same configuration: the
// frictional sheared state restored into an overdamped scene and into an inertial one (rho =
// 1000, e = 0.7: dashpots on every contact, an extra pass over the pairs for them and their
// dissipation). Args: N, inertial (0/1).
void BM_IntegratorModule(benchmark::State& state) {
  const int64_t N = state.range(0);
  auto prepared = shearedState(N, 0.5, 1);
  Scene scene = prepared->scene();
  if (state.range(1)) {
    scene.integrator = IntegratorKind::Inertial;
    scene.density = 1000;
    scene.restitution = 0.7;
  }
  auto sim = restoredAs(*prepared, scene, 1);
  const double grains = static_cast<double>(sim->state().p.size());
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IntegratorModule)
    ->ArgsProduct({{4000}, {0, 1}})
    ->ArgNames({"N", "inertial"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Accuracy knob: the Verlet skin (pairs per grain vs rebuild frequency).
void BM_Skin(benchmark::State& state) {
  auto sim = shearedState(4000, 0.5, 1);
  Scene s = sim->scene();
  s.skin = static_cast<double>(state.range(0)) / 100.0;
  sim->changeParameters(s);
  const double grains = static_cast<double>(sim->state().p.size());
  const int64_t builds0 = sim->neighbors().builds;
  for (auto _ : state) sim->step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_rebuild"] =
      static_cast<double>(state.iterations()) /
      std::max<double>(1.0, static_cast<double>(sim->neighbors().builds - builds0));
}
BENCHMARK(BM_Skin)
    ->Arg(10)
    ->Arg(20)
    ->Arg(30)
    ->Arg(50)
    ->ArgName("skin_percent_of_D")
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace shearlab::bench

BENCHMARK_MAIN();
