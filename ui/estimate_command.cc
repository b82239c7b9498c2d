#include "estimate_command.h"

#include <omp.h>

#include <cstdio>

#include "cli_args.h"
#include "engine/io/preset.h"
#include "engine/physics/simulation.h"
#include "engine/run/estimate.h"
#include "engine/run/faster_route.h"
#include "engine/run/systematics.h"
#include "preset_lookup.h"
#include "run_command.h"

namespace shearlab {

int estimateCommand(const std::vector<std::string>& args) {
  std::string preset;
  std::vector<std::string> sets;
  int threads = 0;
  double rate = 0;
  ArgParser parser("estimate", "shearlab estimate PRESET [--set KEY=VALUE]... [--threads N]",
                   "what a run will cost before it starts: steps, wall time here, memory");
  parser.positional("PRESET", "a preset file or name (as shearlab run takes it)", &preset)
      .option("--set", "KEY=VALUE", "override a preset field (repeatable)",
              [&](const std::string& v) { sets.push_back(v); })
      .option("--threads", "N", "threads (default: as shearlab run would choose)",
              [&](const std::string& v) { threads = parseInteger("--threads", v, 1, 256); })
      .option("--rate", "PARTICLE_STEPS_PER_S",
              "one thread's rate instead of measuring it here (about 0.5 s)",
              [&](const std::string& v) { rate = parseNumber("--rate", v, 1, 1e12, "a rate"); })
      .epilog(
          "The rate is measured on a copy of the scene with at most 400 disks (1,000 for an "
          "implicit scene): the cost per "
          "particle-step hardly depends on N (docs/benchmarks.md). The second line is the "
          "systematic error of Delta, N and dt_factor that the accuracy map measured "
          "(docs/accuracy.md). For a fixed explicit step between walls at J <= 1e-3 (dt_factor "
          "0.1 or coarser) two more lines name the faster route the map measured (the "
          "implicit step with adaptive substeps), priced here on its own measured rate (only "
          "named with --rate, which is the scene's step's), and what the map measured of "
          "it.");
  return runParsed(parser, args, [&] {
    Scene scene;
    try {
      scene = loadPreset(resolvePreset(preset));
      applyOverrides(scene, sets);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "shearlab estimate: %s\n", e.what());
      return int(kExitBadInput);
    }
    CostEstimate first = estimateCost(scene, 1, 1);
    if (threads == 0)
      threads = recommendedThreads(static_cast<size_t>(first.grains), omp_get_max_threads());
    const bool measured = rate == 0;
    if (measured) rate = measureRateOneThread(scene);
    const CostEstimate e = estimateCost(scene, rate, threads);
    std::printf("shearlab estimate: %s: %s\n", scene.name.c_str(), describeCost(e).c_str());
    std::printf("shearlab estimate: %s\n", describeSystematics(scene).c_str());
    if (const auto route = fasterRoute(scene)) {
      std::string priced;  // a given rate is the scene's step's, not the route's
      if (measured) {
        const CostEstimate r =
            estimateCost(route->scene, measureRateOneThread(route->scene), threads);
        char buf[96];
        std::snprintf(buf, sizeof buf, " (%.1fx less here)", e.wallSeconds / r.wallSeconds);
        priced = ": " + describeCost(r) + buf;
        if (route->scene.N > calibrationDisks(route->scene))  // its solves grow with N
          priced += "; priced on " + std::to_string(calibrationDisks(route->scene)) +
                    " disks, where the solves take fewer iterations than in this packing";
      }
      std::printf("shearlab estimate: faster: %s%s\n", setFlags(route->assignments).c_str(),
                  priced.c_str());
      std::printf("shearlab estimate: the route, %s\n", route->measured.c_str());
    }
    return int(kExitOk);
  });
}

}  // namespace shearlab
