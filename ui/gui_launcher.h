// `shearlab gui ...` runs the shearlab-gui executable beside this one (the window links
// another GL provider than the headless commands, so it is its own program).
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int guiCommand(const std::vector<std::string>& args);

}  // namespace shearlab
