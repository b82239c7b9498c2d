// Repeatable cost figure: instructions per particle-step of the shear step, counted by
// callgrind over measuredSteps() only (preparation excluded). Usage, see docs/benchmarks.md:
//   valgrind --tool=callgrind --toggle-collect='*measuredSteps*'
//     ./build/bench/shearlab_instructions N FRICTION STEPS [SKIN [BOUNDARY]]
// BOUNDARY: walls (default) or lees_edwards.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_states.h"

namespace shearlab::bench {
__attribute__((noinline)) void measuredSteps(Simulation& sim, int steps) {
  for (int k = 0; k < steps; ++k) sim.step();
}
}  // namespace shearlab::bench

int main(int argc, char** argv) {
  if (argc < 4 || argc > 6) {
    std::fprintf(stderr, "usage: %s N FRICTION(0|1) STEPS [SKIN [walls|lees_edwards]]\n", argv[0]);
    return 2;
  }
  const long N = std::atol(argv[1]);
  const double mu = std::atoi(argv[2]) ? 0.5 : 0.0;
  const int steps = std::atoi(argv[3]);
  const bool bulk = argc == 6 && std::string(argv[5]) == "lees_edwards";
  auto sim =
      bulk ? shearlab::bench::shearedBulkState(N, mu, 1) : shearlab::bench::shearedState(N, mu, 1);
  if (argc >= 5) {
    shearlab::Scene s = sim->scene();
    s.skin = std::atof(argv[4]);
    sim->changeParameters(s);
  }
  const long builds0 = static_cast<long>(sim->neighbors().builds);
  shearlab::bench::measuredSteps(*sim, steps);
  std::printf("grains %zu steps %d particle-steps %.0f rebuilds %ld pairs/grain %.3f\n",
              sim->state().p.size(), steps, static_cast<double>(sim->state().p.size()) * steps,
              static_cast<long>(sim->neighbors().builds) - builds0,
              static_cast<double>(sim->neighbors().pairCount()) / sim->state().p.size());
  return 0;
}
