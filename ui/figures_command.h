// `shearlab figures DIR [--out OUTDIR]`: a sweep's figures and fits, drawn by the Python
// script tools/figures/shearlab_figures.py (installed as share/shearlab/figures).
#pragma once
#include <string>
#include <vector>

namespace shearlab {

int figuresCommand(const std::vector<std::string>& args);

// The folders searched for shearlab_figures.py, in order: the installed one beside the
// executable (<exe dir>/../share/shearlab/figures), the source tree's seen from a build
// folder (<exe dir>/../tools/figures), the source tree this shearlab was built from.
std::vector<std::string> figuresScriptSearchPath();

}  // namespace shearlab
