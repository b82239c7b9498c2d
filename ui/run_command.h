// `shearlab run PRESET [--out DIR] [--set key=value]... [--threads N] [--force] [--quiet]`
// `shearlab run --resume DIR [--force] [--threads N]`
#pragma once
#include <string>
#include <vector>

namespace shearlab {

// Exit codes shared by the commands.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,    // I/O failure while running
  kExitBadInput = 2,   // usage, preset, checkpoint or output folder problem: nothing was run
  kExitNumerical = 3,  // a numerical guard stopped the run
  kExitInterrupted = 130,
};

int runCommand(const std::vector<std::string>& args);

}  // namespace shearlab
