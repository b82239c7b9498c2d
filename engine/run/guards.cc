#include "engine/run/guards.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "engine/physics/drag.h"
#include "engine/physics/inertia.h"
#include "engine/physics/prepare.h"
#include "engine/physics/simulation.h"
#include "engine/physics/stiffest_mode.h"

namespace shearlab {
namespace {

std::string where(const Simulation& sim) {
  std::ostringstream m;
  m.precision(6);
  if (sim.shearing())
    m << " at shear step " << sim.state().step << " (strain " << sim.strain() << ")";
  else
    m << " at preparation step " << sim.prepSteps() << " (" << phaseName(sim.phase()) << ")";
  return m.str();
}

// The first samples of the shear (a chattering network is sparse at some instants, so one
// look can miss it), then every sample whose interval contains a multiple of
// kStabilityCheckSteps: under 1% of the run's work.
bool stabilityCheckDue(const Simulation& sim) {
  const int64_t step = sim.state().step, interval = sim.scene().stepsPerSample();
  return sim.samples().size() <= kStabilityFirstSamples ||
         step / kStabilityCheckSteps != (step - interval) / kStabilityCheckSteps;
}

std::optional<std::string> nonFiniteParticle(const Simulation& sim) {
  const Particles& p = sim.state().p;
  for (size_t i = 0; i < p.size(); ++i) {
    const char* what = nullptr;
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]))
      what = "position";
    else if (!std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]) || !std::isfinite(p.w[i]))
      what = "velocity";
    else if (!std::isfinite(p.fx[i]) || !std::isfinite(p.fy[i]) || !std::isfinite(p.tq[i]))
      what = "force";
    if (what) return "disk " + std::to_string(p.id[i]) + " has a non-finite " + what + where(sim);
  }
  return std::nullopt;
}

std::optional<std::string> nonFiniteContact(const Simulation& sim) {
  const Particles& p = sim.state().p;
  const NeighborList& nl = sim.neighbors();
  const bool friction = nl.xi.size() == nl.pairs.size();
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      const char* what = nullptr;
      if (!std::isfinite(pk.fn) || !std::isfinite(pk.nx) || !std::isfinite(pk.ny))
        what = "normal force";
      else if (friction && !std::isfinite(nl.xi[k]))
        what = "tangential spring";
      if (what)
        return "the contact between disks " + std::to_string(p.id[i]) + " and " +
               std::to_string(p.id[pk.partner]) + " has a non-finite " + what + where(sim);
    }
  return std::nullopt;
}

std::optional<std::string> nonFiniteWall(const Simulation& sim) {
  const WallState& w = sim.state().walls;
  for (double v : {w.yBottom, w.yTop, w.topVx, w.topVy, w.topShift, w.drag})
    if (!std::isfinite(v)) {
      std::ostringstream m;
      m << "the walls have a non-finite state (y_b = " << w.yBottom << ", y_t = " << w.yTop
        << ", top velocity (" << w.topVx << ", " << w.topVy << "))" << where(sim);
      return m.str();
    }
  return std::nullopt;
}

std::optional<std::string> excessiveOverlap(const Simulation& sim) {
  const Particles& p = sim.state().p;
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
  if (worst <= bound) return std::nullopt;
  std::ostringstream m;
  m.precision(6);
  m << "overlap h/D = " << worst << " between disks " << wi << " and " << wj
    << " exceeds max_overlap = " << bound << where(sim) << "; its normal force is " << worst * kn
    << " p D. ";
  if (sim.shearing() && sim.scene().implicit()) {
    m << "The implicit step is stable at any dt, but a contact that forms during a step is "
         "only felt at the next one: lower dt_factor (now "
      << sim.scene().dt_factor << ")";
    return m.str();
  }
  // Tell apart a time step that does not resolve the contacts from forces that are real.
  const StabilityEstimate st = explicitStability(sim);
  if (st.dtLambda > 2)
    m << "The explicit step is unstable (dt lambda_max = " << st.dtLambda
      << " > 2): lower dt_factor";
  else
    m << "The step is stable (dt lambda_max = " << st.dtLambda
      << "), so the forces are the flow's: stiffen the contacts (lower Delta), lower J, or "
         "start closer to the steady packing (e.g. a lower initial_phi); raise max_overlap only "
         "if the scene is meant to be this soft";
  return m.str();
}

std::optional<std::string> runawayOrEscape(const Simulation& sim) {
  const State& s = sim.state();
  const WallState& w = s.walls;
  const Scene& sc = sim.scene();
  std::ostringstream m;
  m.precision(6);
  const double expected = static_cast<double>(sc.N) * expectedDiskArea(sc) / (0.8 * s.Lx);
  if (w.gap() > 4 * expected + 10 || w.gap() < 0.25 * expected) {
    m << "wall runaway: the gap H = " << w.gap() << " left [" << 0.25 * expected << ", "
      << 4 * expected + 10 << "]" << where(sim);
    return m.str();
  }
  // Out means beyond the outermost grain of a wall: a disk resting on the far side of a
  // wall strip has passed through it, however thin the strip.
  const Particles& p = s.p;
  const auto top = p.heightRange(Kind::TopWall), bottom = p.heightRange(Kind::BottomWall);
  const double topOuter = top ? top->second : w.yTop + 2;  // until wall grains exist
  const double bottomOuter = bottom ? bottom->first : w.yBottom - 2;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    if (p.y[i] > topOuter || p.y[i] < bottomOuter) {
      m << "disk " << p.id[i] << " escaped through a wall (y = " << p.y[i]
        << ", beyond the wall's outermost grain at " << (p.y[i] > topOuter ? topOuter : bottomOuter)
        << "; walls at " << w.yBottom << " and " << w.yTop << ")" << where(sim);
      // A chattering step throws disks through any wall; otherwise the wall has holes.
      const StabilityEstimate st = explicitStability(sim);
      if (st.dtLambda > 2)
        m << ": the explicit step is unstable (dt lambda_max = " << st.dtLambda
          << " > 2): lower dt_factor";
      else
        m << ": a thicker wall_thickness closes the holes";
      return m.str();
    }
  }
  return std::nullopt;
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
  if (auto bad = nonFiniteParticle(sim)) return bad;
  if (auto bad = nonFiniteContact(sim)) return bad;
  if (auto bad = nonFiniteWall(sim)) return bad;
  // Preparation may start from large overlaps and an arbitrary gap: only finiteness counts.
  if (!sim.shearing()) return std::nullopt;
  if (auto bad = excessiveOverlap(sim)) return bad;
  if (auto bad = runawayOrEscape(sim)) return bad;
  if (stabilityCheckDue(sim)) return checkStability(sim);
  return std::nullopt;
}

StabilityEstimate explicitStability(const Simulation& sim, int iterations) {
  // Linearised step: delta r' = -D^-1 K delta r (physics/stiffest_mode.h).
  const State& s = sim.state();
  const ContactLaw& law = sim.contactLaw();
  const NeighborList& nl = sim.neighbors();
  const double dt = sim.stepDt();
  const double rho = sim.shearing() && sim.scene().inertial() ? sim.scene().density : 0.0;
  // In the pre-shear the packing follows the wall affinely: that mode is soft by construction
  // (Simulation::setTopWallDrag), and relative to it the wall is as good as fixed.
  const bool wallMoves = (sim.shearing() && !sim.inPreshear()) || sim.phase() == Phase::Relax;
  const bool friction = law.friction() && nl.xi.size() == nl.pairs.size();
  const ModeWeights w = dragWeights(s, friction, wallMoves ? s.walls.drag : 0.0, rho, dt);
  const double restitution = sim.scene().restitution;
  const NormalDashpots dashpots = rho > 0 && restitution < 1
                                      ? NormalDashpots{dampingRatio(restitution), rho, dt}
                                      : NormalDashpots{};
  StiffestMode mode;
  iterateStiffestMode(s, nl, law, w, iterations, iterations, mode, dashpots);
  return {mode.lambda * dt, mode.wallShare};
}

std::optional<std::string> checkStability(const Simulation& sim) {
  // The implicit step's linearised dynamics are stable at any dt.
  if (!sim.shearing() || sim.scene().implicit()) return std::nullopt;
  const StabilityEstimate st = explicitStability(sim);
  if (!(st.dtLambda > 2)) return std::nullopt;
  const Scene& sc = sim.scene();
  // Where the large-J cap binds, the step is smaller than dt_factor says: advise from the
  // dt_factor the step actually has.
  const double stepFactor = sc.dt_factor * sim.dt() / sc.contactDt();
  std::ostringstream m;
  m.precision(3);
  m << "the explicit time step is unstable: dt lambda_max = " << st.dtLambda
    << " exceeds 2 (lambda_max: the stiffest mode of the contact network";
  if (sc.adaptive_dt) {
    m << ")" << where(sim)
      << " although the adaptive step bounds it by adaptive_stability = " << sc.adaptive_stability
      << " over the contacts in touch: contacts that form within a "
      << "step are not in that bound, so lower adaptive_stability or dt_factor (now "
      << sc.dt_factor << ")";
  } else if (st.wallShare > 0.5) {
    m << ", here mostly the top wall's height)" << where(sim) << "; raise wall_drag above "
      << sc.wall_drag * st.dtLambda / 1.6 << " or lower dt_factor below "
      << stepFactor * 1.6 / st.dtLambda;
  } else {
    m << ")" << where(sim) << "; the contacts chatter and every observable is wrong: lower "
      << "dt_factor below " << stepFactor * 1.6 / st.dtLambda << " (now " << sc.dt_factor << ")";
  }
  return m.str();
}

}  // namespace shearlab
