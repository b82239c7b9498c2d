// `shearlab plot RUN_DIR [--out FILE.png] [--size WxH]`: a run's time series in one PNG.
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int plotCommand(const std::vector<std::string>& args);

}  // namespace shearlab
