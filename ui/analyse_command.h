// `shearlab analyse RUN_DIR [--time-to-steady]`: the steady-state criterion on a run's log,
// without rerunning it: the report the run itself prints, and optionally the first strain at
// which the criterion would have been met had the run stopped there.
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int analyseCommand(const std::vector<std::string>& args);

}  // namespace shearlab
