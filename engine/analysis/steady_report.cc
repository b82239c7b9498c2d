// The human-readable verdict of the steady-state analysis, as the CLI prints it.
#include <cmath>
#include <sstream>

#include "steady_state.h"

namespace shearlab {
namespace {

std::string num(double v) {
  std::ostringstream m;
  m.precision(3);
  m << v;
  return m.str();
}

std::string wall(const char* what, const WallBalance& w) {
  return std::string(what) + " bottom " + num(w.bottom.mean) + " vs top " + num(w.top.mean) +
         " (difference " + num(w.difference.mean) + " +- " + num(w.difference.error) + ")";
}

}  // namespace

std::vector<std::string> steadyStateReport(const SteadyState& st) {
  std::vector<std::string> lines;
  std::ostringstream head;
  head << (st.reached ? "steady state reached: " : "steady state NOT reached (second half used): ")
       << "strain " << num(st.startStrain) << " to " << num(st.endStrain) << " (" << st.samples
       << " samples, " << st.blocks << " blocks of " << num(st.blockStrain) << " strain)";
  if (st.preshearEnd > 0) head << ", pre-shear up to strain " << num(st.preshearEnd) << " excluded";
  lines.push_back(head.str());
  for (const auto& r : st.reasons) lines.push_back("not steady: " + r);

  if (!st.drift.empty()) {
    std::ostringstream d;
    d << "drift over the window (change, error of the mean):";
    const char* sep = " ";
    for (const auto& [name, x] : st.drift) {
      d << sep << name << " " << num(x.change) << " (" << num(x.meanError) << ")"
        << (x.significant ? " DRIFTS" : "");
      sep = ", ";
    }
    lines.push_back(d.str());
  }
  if (st.pressure.evaluated || st.shear.evaluated) {
    const bool ok = st.pressure.balanced && st.shear.balanced;
    lines.push_back("force balance: " + wall("p", st.pressure) + ", " + wall("sigma", st.shear) +
                    (ok ? ": balanced" : ": NOT balanced"));
  }
  if (!st.reached && std::isfinite(st.moreStrain)) {
    std::string because = st.moreStrainQuantity.empty()
                              ? st.moreStrainMethod
                              : st.moreStrainQuantity + ": " + st.moreStrainMethod;
    lines.push_back("estimate: about " + num(st.moreStrain) + " more strain needed (" + because +
                    ")");
  }
  return lines;
}

}  // namespace shearlab
