// shearlab command line: run | analyse | render | schema | version.
#include <cstdio>
#include <string>
#include <vector>

#include "analyse_command.h"
#include "engine/version.h"
#include "render_command.h"
#include "run_command.h"
#include "schema_command.h"

namespace {
const char kHelp[] =
    "shearlab: sheared 2D suspensions of frictional disks\n"
    "\n"
    "  shearlab run PRESET [--out DIR] [--set key=value]... [--threads N] [--force] [--quiet]\n"
    "      run a preset headless: DIR/observables.jsonl, summary.json, final.xyz, checkpoint.bin\n"
    "      --frames [--frames-every STRAIN] [--size WxH] [--color MODE]: PNG frames in DIR/frames\n"
    "      --from RUN_DIR: warm start from another run's final state (same N), pre-shear first\n"
    "      --set until_steady=true: stop as soon as the steady-state criterion is met\n"
    "  shearlab run --resume DIR      continue an interrupted run exactly where it stopped\n"
    "  shearlab analyse RUN_DIR [--time-to-steady]\n"
    "      the steady-state criterion on a run's log: window, drifts, force balance, estimate\n"
    "  shearlab render STATE.xyz --out FRAME.png [--color MODE] [--size WxH]\n"
    "      one picture of a saved state (its contacts from STATE.contacts if present)\n"
    "  shearlab schema [--markdown]   every preset field with unit, default and allowed range\n"
    "  shearlab version\n";
}

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kHelp, args.empty() ? stderr : stdout);
    return args.empty() ? shearlab::kExitBadInput : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  if (command == "run") return shearlab::runCommand(args);
  if (command == "render") return shearlab::renderCommand(args);
  if (command == "analyse" || command == "analyze") return shearlab::analyseCommand(args);
  if (command == "schema") return shearlab::schemaCommand(args);
  if (command == "version" || command == "--version") {
    std::printf("shearlab %s\n", shearlab::kVersion);
    return 0;
  }
  std::fprintf(stderr, "shearlab: unknown command '%s'\n\n%s", command.c_str(), kHelp);
  return shearlab::kExitBadInput;
}
