// shearlab command line: run | analyse | render | plot | figures | schema | version. Every
// subcommand parses its arguments with ArgParser (ui/cli_args.h) and answers --help.
#include <cstdio>
#include <string>
#include <vector>

#include "analyse_command.h"
#include "cli_args.h"
#include "engine/version.h"
#include "estimate_command.h"
#include "figures_command.h"
#include "gui_launcher.h"
#include "plot_command.h"
#include "render_command.h"
#include "replay_command.h"
#include "run_command.h"
#include "schema_command.h"
#include "sweep_command.h"

namespace {
const char kHelp[] =
    "shearlab: sheared 2D suspensions of frictional disks\n"
    "\n"
    "usage: shearlab COMMAND [ARGS]   (shearlab COMMAND --help: every option of COMMAND)\n"
    "\n"
    "  run PRESET [--out DIR] [--set key=value]... [--dump-every STRAIN] [--frames] ...\n"
    "      run a preset headless: DIR/observables.jsonl, summary.json, final.xyz, checkpoint.bin\n"
    "  run --resume DIR\n"
    "      continue an interrupted run exactly where it stopped\n"
    "  analyse RUN_DIR [--time-to-steady]\n"
    "      the steady-state criterion on a run's log: window, drifts, force balance, estimate\n"
    "  render STATE.xyz --out FRAME.png [--color MODE] [--size WxH] [--arrows] [--range X]\n"
    "         [--contacts FILE]\n"
    "      one picture of a saved state (its contacts from STATE.contacts if present)\n"
    "  gui [PRESET | RUN_DIR] [--out DIR] [--script FILE]\n"
    "      the interactive workbench: watch the flow, change mu_p or J live, rewind, branch\n"
    "  estimate PRESET [--set key=value]... [--threads N]\n"
    "      what a run will cost before it starts: steps, wall time here, memory\n"
    "  replay RUN_DIR [--out DIR]\n"
    "      the run again headless with its logged edits (window, script); every sample checked\n"
    "  sweep SWEEP.json [--out DIR] [--jobs N] | --slurm [--submit] | --collect DIR\n"
    "      many runs of a (mu_p, J) grid, resumable, chained by warm starts: DIR/sweep.csv\n"
    "  plot RUN_DIR [--out FILE.png] [--size WxH]\n"
    "      mu, phi, J, chi, L and the dissipation split against strain, steady window shaded\n"
    "  figures DIR [--out OUTDIR]\n"
    "      a sweep's figures (phase diagram, flow curves, scalings) and fits.json (python3)\n"
    "  schema [--markdown]\n"
    "      every preset field with unit, default and allowed range\n"
    "  version, --version\n"
    "      the version\n"
    "\n"
    "A PRESET is a file or a name: `shearlab run demo` reads presets/demo.json from this\n"
    "folder, else from the installed presets (share/shearlab/presets beside bin/).\n"
    "Exit codes: 0 done, 1 failure, 2 bad input or usage, 3 numerical failure, 130 / 143\n"
    "stopped by SIGINT / SIGTERM (a checkpoint is written: --resume continues).\n";

using Command = int (*)(const std::vector<std::string>&);

int versionCommand(const std::vector<std::string>& args) {
  shearlab::ArgParser parser("version", "shearlab version   (or shearlab --version)",
                             "Prints the version of this shearlab.");
  return shearlab::runParsed(parser, args, [] {
    std::printf("shearlab %s\n", shearlab::kVersion);
    return 0;
  });
}

#ifndef SHEARLAB_HAVE_PLOT
// `plot` in a build without the renderer: its help says so, anything else fails.
int plotUnavailable(const std::vector<std::string>& args) {
  const char* why = "this shearlab has no renderer (GL, ImGui, libpng): plot is not built\n";
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: shearlab plot RUN_DIR [--out FILE.png] [--size WxH]\n\n%s\n"
          "  -h, --help  this help\n",
          why);
      return 0;
    }
  std::fprintf(stderr, "shearlab: %s", why);
  return shearlab::kExitFailure;
}
#endif

Command commandNamed(const std::string& name) {
  if (name == "run") return shearlab::runCommand;
  if (name == "sweep") return shearlab::sweepCommand;
  if (name == "render") return shearlab::renderCommand;
  if (name == "analyse" || name == "analyze") return shearlab::analyseCommand;
  if (name == "schema") return shearlab::schemaCommand;
  if (name == "gui") return shearlab::guiCommand;
  if (name == "replay") return shearlab::replayCommand;
  if (name == "estimate") return shearlab::estimateCommand;
  if (name == "figures") return shearlab::figuresCommand;
  if (name == "version") return versionCommand;
#ifdef SHEARLAB_HAVE_PLOT
  if (name == "plot") return shearlab::plotCommand;
#else
  if (name == "plot") return plotUnavailable;
#endif
  return nullptr;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fputs(kHelp, stderr);
    return shearlab::kExitBadInput;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  if (command == "help" || command == "--help" || command == "-h") {
    // `shearlab help run` is `shearlab run --help`.
    if (!args.empty()) {
      if (const Command c = commandNamed(args[0])) return c({"--help"});
      std::fprintf(stderr, "shearlab: unknown command '%s'\n\n%s", args[0].c_str(), kHelp);
      return shearlab::kExitBadInput;
    }
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (command == "--version" || command == "-V") return versionCommand(args);
  if (const Command c = commandNamed(command)) return c(args);
  std::fprintf(stderr, "shearlab: unknown command '%s'\n\n%s", command.c_str(), kHelp);
  return shearlab::kExitBadInput;
}
