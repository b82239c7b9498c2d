// shearlab command line: run | analyse | render | plot | schema | version. Every subcommand parses
// its arguments with ArgParser (ui/cli_args.h) and answers --help.
#include <cstdio>
#include <string>
#include <vector>

#include "analyse_command.h"
#include "engine/version.h"
#include "gui_launcher.h"
#include "plot_command.h"
#include "render_command.h"
#include "replay_command.h"
#include "run_command.h"
#include "schema_command.h"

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
    "  replay RUN_DIR [--out DIR]\n"
    "      the run again headless with its logged edits (window, script); every sample checked\n"
    "  plot RUN_DIR [--out FILE.png] [--size WxH]\n"
    "      mu, phi, J, chi, L and the dissipation split against strain, steady window shaded\n"
    "  schema [--markdown]\n"
    "      every preset field with unit, default and allowed range\n"
    "  version, --version\n"
    "      the version\n";

using Command = int (*)(const std::vector<std::string>&);

Command commandNamed(const std::string& name) {
  if (name == "run") return shearlab::runCommand;
  if (name == "render") return shearlab::renderCommand;
  if (name == "analyse" || name == "analyze") return shearlab::analyseCommand;
  if (name == "schema") return shearlab::schemaCommand;
  if (name == "gui") return shearlab::guiCommand;
  if (name == "replay") return shearlab::replayCommand;
#ifdef SHEARLAB_HAVE_PLOT
  if (name == "plot") return shearlab::plotCommand;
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
  if (command == "version" || command == "--version" || command == "-V") {
    if (!args.empty() && args[0] != "--help" && args[0] != "-h") {
      std::fprintf(stderr, "shearlab version: unexpected argument %s\n", args[0].c_str());
      return shearlab::kExitBadInput;
    }
    std::printf("shearlab %s\n", shearlab::kVersion);
    return 0;
  }
  if (const Command c = commandNamed(command)) return c(args);
  if (command == "plot") {
    std::fputs("shearlab: plot is not built: this shearlab has no renderer (GL, ImGui, libpng)\n",
               stderr);
    return shearlab::kExitFailure;
  }
  std::fprintf(stderr, "shearlab: unknown command '%s'\n\n%s", command.c_str(), kHelp);
  return shearlab::kExitBadInput;
}
