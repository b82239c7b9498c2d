// What one implicit step costs and why: wall time per step, linear solves per step (one more
// per round of contact-state switches) and CG iterations per step, over the first shear steps
// of a scene after its preparation. docs/accuracy.md "The implicit step" quotes it:
//   build/bench/shearlab_implicit_solver presets/demo.json DT_FACTOR [cg|cholesky] [key=value...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/io/preset.h"
#include "engine/physics/simulation.h"

int main(int argc, char** argv) {
  using namespace shearlab;
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: shearlab_implicit_solver PRESET DT_FACTOR [cg|cholesky] [key=value...]\n");
    return 2;
  }
  try {
    Scene sc = loadPreset(argv[1]);
    std::vector<std::string> sets = {"integrator=overdamped_implicit",
                                     std::string("dt_factor=") + argv[2]};
    if (argc > 3) sets.push_back(std::string("implicit_solver=") + argv[3]);
    for (int k = 4; k < argc; ++k) sets.emplace_back(argv[k]);
    applyOverrides(sc, sets);
    Simulation sim(sc);
    sim.finishPreparation();
    constexpr int kSteps = 300;
    int64_t iterations = 0, solves = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kSteps; ++k) {
      sim.advance(1);
      iterations += sim.lastImplicitSolve().iterations;
      solves += sim.lastImplicitSolve().solves;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "N %lld, dt_factor %s, %s: %.2f ms per step, %.2f solves and %.1f CG iterations per "
        "step, %lld unknowns\n",
        (long long)sc.N, argv[2], argc > 3 ? argv[3] : "cg", 1e3 * seconds / kSteps,
        double(solves) / kSteps, double(iterations) / kSteps,
        (long long)sim.lastImplicitSolve().unknowns);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shearlab_implicit_solver: %s\n", e.what());
    return 2;
  }
  return 0;
}
