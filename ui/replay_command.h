// `shearlab replay RUN_DIR`: the run again, headless, with its logged edits; every sample checked.
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int replayCommand(const std::vector<std::string>& args);

}  // namespace shearlab
