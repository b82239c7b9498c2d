// `shearlab estimate PRESET [--set K=V]...`: steps, wall time on this machine and memory of a
// run before it starts.
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int estimateCommand(const std::vector<std::string>& args);

}  // namespace shearlab
