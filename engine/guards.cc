#include "guards.h"

#include <cmath>
#include <sstream>

#include "prepare.h"
#include "simulation.h"

namespace shearlab {
namespace {

std::string where(const Simulation& sim) {
  std::ostringstream m;
  m.precision(6);
  if (sim.phase() == Phase::Shear || sim.phase() == Phase::Done)
    m << " at shear step " << sim.state().step << " (strain " << sim.strain() << ")";
  else
    m << " at preparation step " << sim.prepSteps() << " (" << phaseName(sim.phase()) << ")";
  return m.str();
}

}  // namespace

std::optional<std::string> checkStep(const Simulation& sim) {
  const StepRecord& r = sim.lastStep();
  const WallState& w = sim.state().walls;
  if (std::isfinite(r.D_visc) && std::isfinite(r.P_ext) && std::isfinite(w.topVy) &&
      std::isfinite(w.yTop) && std::isfinite(r.previousContacts.total()))
    return std::nullopt;
  if (auto full = checkState(sim)) return full;
  return "a non-finite energy or wall velocity appeared" + where(sim);
}

std::optional<std::string> checkState(const Simulation& sim) {
  const State& s = sim.state();
  const Particles& p = s.p;
  std::ostringstream m;
  m.precision(6);
  for (size_t i = 0; i < p.size(); ++i) {
    const char* what = nullptr;
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]))
      what = "position";
    else if (!std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]) || !std::isfinite(p.w[i]))
      what = "velocity";
    else if (!std::isfinite(p.fx[i]) || !std::isfinite(p.fy[i]) || !std::isfinite(p.tq[i]))
      what = "force";
    if (what) {
      m << "disk " << p.id[i] << " has a non-finite " << what << where(sim);
      return m.str();
    }
  }
  const NeighborList& nl = sim.neighbors();
  const double kn = sim.contactLaw().kn;
  double worst = 0;
  int32_t wi = -1, wj = -1;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
      if (nl.pairs[k].fn > worst * kn) {
        worst = nl.pairs[k].fn / kn;
        wi = p.id[i];
        wj = p.id[nl.pairs[k].partner];
      }
  const double bound = sim.scene().max_overlap;
  const bool preparing = sim.phase() == Phase::Sediment || sim.phase() == Phase::Relax;
  if (!preparing && worst > bound) {
    m << "overlap h/D = " << worst << " between disks " << wi << " and " << wj
      << " exceeds max_overlap = " << bound << where(sim)
      << "; lower dt_factor or raise max_overlap if the scene is meant to be this soft";
    return m.str();
  }
  if (preparing) return std::nullopt;
  const WallState& w = s.walls;
  const Scene& sc = sim.scene();
  const double expected = static_cast<double>(sc.N) * expectedDiskArea(sc) / (0.8 * s.Lx);
  if (w.gap() > 4 * expected + 10 || w.gap() < 0.25 * expected) {
    m << "wall runaway: the gap H = " << w.gap() << " left [" << 0.25 * expected << ", "
      << 4 * expected + 10 << "]" << where(sim);
    return m.str();
  }
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    if (p.y[i] > w.yTop + 2 || p.y[i] < w.yBottom - 2) {
      m << "disk " << p.id[i] << " escaped through a wall (y = " << p.y[i] << ", walls at "
        << w.yBottom << " and " << w.yTop << ")" << where(sim);
      return m.str();
    }
  }
  return std::nullopt;
}

}  // namespace shearlab
