// What the adaptive step costs against the fixed one in the same process, in a steady state:
// a finished run (its folder, copied aside) continues for STEPS steps with the given edits
// (e.g. adaptive_dt=false dt_factor=0.1, or adaptive_stability=1.3), and prints the wall time
// per unit strain, the substeps per step and their length in contact times; for the implicit
// step also its solves, CG iterations and unsettled contacts per substep.
// docs/accuracy.md "The adaptive step" quotes it:
//   build/bench/shearlab_adaptive_step RUN_DIR STEPS [key=value...]
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/run/run.h"

int main(int argc, char** argv) {
  using namespace shearlab;
  namespace fs = std::filesystem;
  if (argc < 3) {
    std::fprintf(stderr, "usage: shearlab_adaptive_step RUN_DIR STEPS [key=value...]\n");
    return 2;
  }
  const fs::path copy =
      fs::temp_directory_path() / ("shearlab-adaptive-" + std::to_string(::getpid()));
  try {
    fs::copy(argv[1], copy, fs::copy_options::recursive);
    std::unique_ptr<Run> run = Run::resume(copy.string(), false, 1);
    // Past the run's end, then the edits (values as JSON: numbers, true/false).
    run->setParameter("strain", run->scene().strain + 1e3, "bench");
    for (int k = 3; k < argc; ++k) {
      const std::string kv = argv[k];
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("expected key=value: " + kv);
      run->setParameter(kv.substr(0, eq), nlohmann::json::parse(kv.substr(eq + 1)), "bench");
    }
    const Simulation& sim = run->simulation();
    const long steps = std::atol(argv[2]);
    int64_t substeps = 0, solves = 0, iterations = 0, unsettled = 0;
    const double strain0 = sim.strain();
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      run->advance(1);
      substeps += sim.substeps();
      const ImplicitSolveStats& solve = sim.lastImplicitSolve();  // each step's last substep
      solves += solve.solves, iterations += solve.iterations, unsettled += solve.unsettled;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Scene& sc = sim.scene();
    const double contactTime = sc.contactDt() / sc.dt_factor;
    const double perStep = double(substeps) / double(steps);
    std::printf(
        "%.4g s per strain, %.2f substeps per step of %.3g contact times, %.3g ms per substep\n",
        seconds / (sim.strain() - strain0), perStep, sc.dt() / perStep / contactTime,
        1e3 * seconds / double(substeps));
    if (sc.implicit())
      std::printf(
          "implicit, each step's last substep: %.2f solves, %.1f CG iterations, %.2f contacts "
          "left unsettled\n",
          double(solves) / double(steps), double(iterations) / double(steps),
          double(unsettled) / double(steps));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shearlab_adaptive_step: %s\n", e.what());
    fs::remove_all(copy);
    return 1;
  }
  fs::remove_all(copy);
  return 0;
}
