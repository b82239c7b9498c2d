#include "analyse_command.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "cli_args.h"
#include "engine/analysis/steady_state.h"
#include "engine/io/observable_log.h"
#include "run_command.h"

namespace shearlab {
namespace {

// Logs written before samples carried gamma_dot and Omega: take them from the header.
void fillOlderSamples(const nlohmann::json& header, std::vector<Sample>& samples) {
  const auto& derived = header.value("derived", nlohmann::json::object());
  const double gammaDot = derived.value("gamma_dot", NAN), Lx = derived.value("Lx", NAN);
  for (Sample& s : samples) {
    if (s.gamma_dot == 0) s.gamma_dot = gammaDot;
    if (s.Omega == 0) s.Omega = Lx * s.H;
  }
}

int analyse(const std::string& dir, bool timeToSteady) {
  LogContents log;
  try {
    log = readObservableLog(dir + "/observables.jsonl");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shearlab: cannot analyse '%s': %s\n", dir.c_str(), e.what());
    return kExitBadInput;
  }
  fillOlderSamples(log.header, log.samples);
  const auto& parameters = log.header.value("parameters", nlohmann::json::object());
  SteadyCriteria c;
  c.transientBlock = parameters.value("transient_block", c.transientBlock);
  c.errorBlock = parameters.value("error_block", c.errorBlock);
  if (log.samples.empty()) {
    std::fprintf(stderr, "shearlab: '%s' holds no samples yet\n", dir.c_str());
    return kExitBadInput;
  }
  const SteadyState st = analyseSteadyState(log.samples, c);
  std::printf("%s: %zu samples to strain %.4g\n", dir.c_str(), log.samples.size(),
              log.samples.back().strain);
  for (const auto& line : steadyStateReport(st)) std::printf("  %s\n", line.c_str());
  if (timeToSteady) {
    const double found = strainWhenFirstSteady(log.samples, c);
    if (std::isfinite(found))
      std::printf(
          "  time to steady: the criterion is first met when the run stops at strain "
          "%.4g\n",
          found);
    else
      std::printf("  time to steady: not met within the %.4g strains of this run\n",
                  log.samples.back().strain);
  }
  return kExitOk;
}

}  // namespace

int analyseCommand(const std::vector<std::string>& args) {
  std::string dir;
  bool timeToSteady = false;
  ArgParser parser(
      "analyse", "shearlab analyse RUN_DIR [--time-to-steady]",
      "Applies the steady-state criterion to a run's log (RUN_DIR/observables.jsonl):\n"
      "the window, the drifts, force balance and the estimate of further strain.");
  parser.positional("RUN_DIR", "a folder written by shearlab run (finished or not)", &dir)
      .flag("--time-to-steady", "also the first strain at which the criterion is met",
            &timeToSteady);
  return runParsed(parser, args, [&] { return analyse(dir, timeToSteady); });
}

}  // namespace shearlab
