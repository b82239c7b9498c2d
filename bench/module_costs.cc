// The price of each physics or analysis module a scene can switch on, as a repeatable figure:
// instructions per particle-step of a whole run step (samples and analyses included), counted by
// callgrind over measuredRun() only. One module differs from the base per invocation; the base is
// the sheared frictional 1,000-disk state between walls, overdamped, at J = 0.1, with no sample
// in the counted steps: modules that sample do so after every step, so the cost of one sample
// (and of one pebble-game analysis) is the difference divided by the steps.
//   valgrind --tool=callgrind --toggle-collect='*measuredRun*' build/bench/shearlab_modules MODULE
//   [STEPS]
// bench/module_costs.sh runs every module and prints the table of docs/benchmarks.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>

#include "bench_states.h"

namespace shearlab::bench {
__attribute__((noinline)) void measuredRun(Simulation& sim, int steps) {
  sim.advance(steps);
}

namespace {
constexpr int64_t kDisks = 1000;
constexpr double kJ = 0.1;

struct Module {
  const char* what;
  std::function<void(Scene&)> edit;  // applied to the base scene
  bool bulk = false;                 // a Lees-Edwards box instead of walls
};

const std::map<std::string, Module>& modules() {
  // No sample falls in the counted steps unless a module asks for them (a sample every strain).
  static const std::map<std::string, Module> m = {
      {"base", {"friction, walls, overdamped, no sample", [](Scene&) {}}},
      {"frictionless",
       {"mu_p = 0: no tangential springs, no torques, no rotation", [](Scene& s) { s.mu_p = 0; }}},
      {"lees_edwards", {"a Lees-Edwards box with its barostat", [](Scene&) {}, true}},
      {"inertial",
       {"integrator inertial (rho = 1000, e = 0.7)",
        [](Scene& s) {
          s.integrator = IntegratorKind::Inertial;
          s.density = 1000;
          s.restitution = 0.7;
        }}},
      {"samples",
       {"a sample (observables, gap profile) after every step",
        [](Scene& s) { s.sample_every = s.gammaDot() * s.dt(); }}},
      {"rigidity",
       {"a sample and the pebble game after every step",
        [](Scene& s) { s.sample_every = s.rigidity_every = s.gammaDot() * s.dt(); }}},
  };
  return m;
}
}  // namespace
}  // namespace shearlab::bench

int main(int argc, char** argv) {
  using namespace shearlab;
  const auto& all = bench::modules();
  const auto it = argc >= 2 ? all.find(argv[1]) : all.end();
  if (argc < 2 || argc > 3 || it == all.end()) {
    std::fprintf(stderr, "usage: %s MODULE [STEPS]   MODULE one of:\n", argv[0]);
    for (const auto& [name, m] : all) std::fprintf(stderr, "  %-22s %s\n", name.c_str(), m.what);
    return 2;
  }
  const int steps = argc == 3 ? std::atoi(argv[2]) : 256;
  const bench::Module& module = it->second;
  auto prepared = module.bulk ? bench::shearedBulkState(bench::kDisks, 0.5, 1)
                              : bench::shearedState(bench::kDisks, 0.5, 1);
  Scene scene = prepared->scene();
  scene.J = bench::kJ;
  scene.sample_every = 1.0;
  module.edit(scene);
  auto sim = bench::restoredAs(*prepared, scene, 1);
  sim->changeParameters(scene);  // sampling intervals and the end step from this scene
  const size_t samples0 = sim->samples().size();
  bench::measuredRun(*sim, steps);
  size_t analyses = 0;
  for (size_t k = samples0; k < sim->samples().size(); ++k)
    analyses += std::isnan(sim->samples()[k].rigid_clusters) ? 0 : 1;
  std::printf("module %s grains %zu steps %d particle-steps %.0f samples %zu rigidity %zu\n",
              argv[1], sim->state().p.size(), steps,
              static_cast<double>(sim->state().p.size()) * steps, sim->samples().size() - samples0,
              analyses);
  return 0;
}
