// `shearlab sweep SWEEP.json [--out DIR] [--jobs N]`: the points of a sweep file, each an
// ordinary run in DIR/points/NAME, gathered into DIR/sweep.csv and DIR/sweep.json; `--slurm`
// writes (and `--submit` submits) a job array instead; `--collect DIR` gathers the table.
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int sweepCommand(const std::vector<std::string>& args);

}  // namespace shearlab
