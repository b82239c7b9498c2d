#include "engine/physics/integrators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/physics/disk_move.h"
#include "engine/physics/thread_team.h"

namespace shearlab {
namespace {

void applySedimentation(State& s, const Sedimentation& sed) {
  Particles& p = s.p;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    p.fy[i] -= sed.gravity * M_PI * p.R[i] * p.R[i];
    const double h = p.R[i] - p.y[i];
    if (h > 0) p.fy[i] += sed.floorKn * h;
  }
}

struct RowResult {
  double dvisc = 0;
  double maxDisp2 = 0;
  double maxU2 = 0, maxSpin2 = 0;  // squared non-affine speed and R domega
  int32_t topWallLeft = 0;         // Movers::AllButTopWall: the top wall's grains not moved
};

// Which grains a row's pass moves: all of them once the boundary has set the wall velocities,
// or (rows moved during the force pass, before the wall forces are summed) all but the top
// wall's, which the boundary's own list moves after.
enum class Movers { All, AllButTopWall };

// Per-row results, reused from step to step (one set per calling thread: no allocation).
// Hold the result in a local reference: a lambda naming the thread_local would see each
// thread's own copy.
std::vector<RowResult>& rowResults(int rows) {
  thread_local std::vector<RowResult> row;
  row.assign(rows, RowResult{});
  return row;
}

template <bool Friction, bool Capped, Movers Which>
void integrateRow(State& s, const NeighborList& nl, const AffineFlow& flow, double dt, double cap,
                  double sinceBuild, int32_t begin, int32_t end, RowResult& out) {
  Particles& p = s.p;
  const uint8_t* __restrict kinds = p.kind.data();
  const double* __restrict R = p.R.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict tq = p.tq.data();
  const DiskMotion motion(p, nl, flow.gammaDot * sinceBuild, flow.origin);
  const AffineFlow f = flow;  // a local copy: stores to the disks cannot change it
  const double invDrag = 1.0 / translationalDrag();
  const double cd = translationalDrag();
  const double wa = f.omega();
  const double topVx = s.walls.topVx, topVy = s.walls.topVy;
  double dvisc = 0, maxDisp2 = 0, maxU2 = 0, maxSpin2 = 0;
  int32_t topWallLeft = 0;
  for (int32_t i = begin; i < end; ++i) {
    const uint8_t kind = kinds[i];
    double vx, vy, w;
    if (kind == static_cast<uint8_t>(Kind::Free)) {
      const double yi = motion.y(i);  // through the mover: it writes y after
      const double vax = f.vx(yi);
      double ux = fx[i] * invDrag, uy = fy[i] * invDrag;  // non-affine velocity
      if (Capped) {
        const double u = std::sqrt(ux * ux + uy * uy) * dt;
        if (u > cap) ux *= cap / u, uy *= cap / u;
      }
      vx = vax + ux;
      vy = f.vy(yi) + uy;
      maxU2 = std::max(maxU2, ux * ux + uy * uy);
      const double Ri = R[i];
      if (Friction) {
        double dw = tq[i] / rotationalDrag(Ri);
        if (Capped && std::abs(dw) * Ri * dt > cap) dw = std::copysign(cap / (Ri * dt), dw);
        maxSpin2 = std::max(maxSpin2, Ri * Ri * dw * dw);
        w = wa + dw;
        dvisc += cd * (vx * ux + vy * uy + (4.0 / 3.0) * Ri * Ri * w * dw);
      } else {
        w = wa;
        dvisc += cd * (vx * ux + vy * uy);
      }
    } else if (kind == static_cast<uint8_t>(Kind::TopWall)) {
      if (Which == Movers::AllButTopWall) {
        ++topWallLeft;
        continue;
      }
      vx = topVx, vy = topVy, w = 0;
    } else {
      vx = 0, vy = 0, w = 0;
    }
    maxDisp2 = std::max(maxDisp2, motion.move(i, vx, vy, w, dt));
  }
  out.dvisc = dvisc;
  out.maxDisp2 = maxDisp2;
  out.maxU2 = maxU2;
  out.maxSpin2 = maxSpin2;
  out.topWallLeft = topWallLeft;
}

// Returns the number of the top wall's grains the rows left.
int32_t sumRows(const std::vector<RowResult>& row, StepRecord& rec) {
  double maxU2 = 0, maxSpin2 = 0;
  int32_t topWallLeft = 0;
  for (const auto& r : row) {
    topWallLeft += r.topWallLeft;
    rec.D_visc += r.dvisc;
    rec.maxDisp2 = std::max(rec.maxDisp2, r.maxDisp2);
    maxU2 = std::max(maxU2, r.maxU2);
    maxSpin2 = std::max(maxSpin2, r.maxSpin2);
  }
  rec.maxSpeed = std::sqrt(maxU2) + std::sqrt(maxSpin2);
  return topWallLeft;
}

// Forces, then the boundary, then every row moved: for steps whose affine flow or forces the
// boundary's sums change (the pre-shear barostat, sedimentation).
template <bool Friction, bool Capped>
void stepInTwoPasses(State& s, NeighborList& nl, Boundary* boundary, const StepInputs& in,
                     StepRecord& rec) {
  computeContactForces(s, nl, in.law, laggedDt(in), in.previousValid, rec.previousContacts,
                       in.threads, nullptr, in.pairPass);
  if (in.sedimentation) applySedimentation(s, *in.sedimentation);
  const AffineFlow flow = applyBoundary(s, boundary, in, rec);
  const int rows = static_cast<int>(nl.rows());
  std::vector<RowResult>& row = rowResults(rows);
  const double sinceBuild = s.time + in.dt - nl.time0;
  const double cap = in.maxDisplacement;
  ThreadTeam::run(in.threads, [&](int t, int T) {  // each row's result is its own: any split
    const auto [first, last] = rowShare(rows, t, T);
    for (int r = first; r < last; ++r)
      integrateRow<Friction, Capped, Movers::All>(s, nl, flow, in.dt, cap, sinceBuild,
                                                  nl.rowStart[r], nl.rowStart[r + 1], row[r]);
  });
  sumRows(row, rec);
}

// The same step with the rows moved inside the force pass, each as soon as it is ready
// (contacts.h): one threaded region instead of two, and the rows still in cache. The free
// disks' affine flow is known before the pass; only the top wall's grains wait for the
// boundary. Free disks get the same velocities, to the bit, as in two passes.
template <bool Friction, bool Capped>
void stepInOnePass(State& s, NeighborList& nl, Boundary& boundary, const StepInputs& in,
                   StepRecord& rec) {
  // A list from before the particles were last re-sorted would move other grains at the
  // wall's speed: refuse it before anything moves.
  const std::vector<int32_t>& driven = boundary.drivenGrains();
  for (int32_t i : driven)
    if (i < 0 || static_cast<size_t>(i) >= s.p.size() ||
        s.p.kind[i] != static_cast<uint8_t>(Kind::TopWall))
      throw std::logic_error("the boundary's grain list is stale: grain " + std::to_string(i) +
                             " is not the top wall's (reindex after every neighbour rebuild)");
  const AffineFlow flow{in.gammaDot, boundary.affineOrigin(s)};
  const int rows = static_cast<int>(nl.rows());
  std::vector<RowResult>& row = rowResults(rows);
  const double sinceBuild = s.time + in.dt - nl.time0;
  const double cap = in.maxDisplacement;
  const RowReady moveRow = [&](int r) {
    integrateRow<Friction, Capped, Movers::AllButTopWall>(
        s, nl, flow, in.dt, cap, sinceBuild, nl.rowStart[r], nl.rowStart[r + 1], row[r]);
  };
  computeContactForces(s, nl, in.law, laggedDt(in), in.previousValid, rec.previousContacts,
                       in.threads, &moveRow, in.pairPass);
  applyBoundary(s, &boundary, in, rec);
  // Listed grains are all the wall's; as many as the rows left means they are all of them.
  const size_t left = static_cast<size_t>(sumRows(row, rec));
  if (driven.size() != left)
    throw std::logic_error("the boundary's grain list is stale: " + std::to_string(driven.size()) +
                           " listed, " + std::to_string(left) +
                           " top-wall grains (reindex after every neighbour rebuild)");
  const DiskMotion motion(s.p, nl, flow.gammaDot * sinceBuild, flow.origin);
  for (int32_t i : driven)
    rec.maxDisp2 = std::max(rec.maxDisp2, motion.move(i, s.walls.topVx, s.walls.topVy, 0.0, in.dt));
}

template <bool Friction, bool Capped>
void stepT(State& s, NeighborList& nl, Boundary* boundary, const StepInputs& in, StepRecord& rec) {
  // Where the boundary's sums change the flow or the forces (the pre-shear barostat,
  // sedimentation), the rows wait for them. So they do without a boundary, which has no list
  // of the top wall's grains, and before the list has rows at all.
  if (!boundary || nl.rows() == 0 || in.sedimentation || in.affineDilation)
    stepInTwoPasses<Friction, Capped>(s, nl, boundary, in, rec);
  else
    stepInOnePass<Friction, Capped>(s, nl, *boundary, in, rec);
}

}  // namespace

AffineFlow applyBoundary(State& s, Boundary* boundary, const StepInputs& in, StepRecord& rec) {
  AffineFlow flow{in.gammaDot, 0.0};
  if (!boundary) return flow;
  flow.origin = boundary->affineOrigin(s);
  rec.walls = boundary->imposeVelocities(s, in.gammaDot);
  if (in.holdTopWall) s.walls.topVy = 0;
  if (in.affineDilation) {
    const double meanLoad = 0.5 * (rec.walls.topY - rec.walls.bottomY);
    s.walls.topVy = (meanLoad - in.pressure * s.Lx) / s.walls.drag;
    flow.dilation = s.walls.topVy / s.walls.gap();
  }
  if (in.maxDisplacement > 0) {  // preparation: the wall obeys the same cap
    double& vy = s.walls.topVy;
    if (std::abs(vy) * in.dt > in.maxDisplacement)
      vy = std::copysign(in.maxDisplacement / in.dt, vy);
  }
  rec.P_ext = boundary->externalPower(s, rec.walls);
  return flow;
}

StepRecord OverdampedExplicit::step(State& s, NeighborList& nl, Boundary* boundary,
                                    const StepInputs& in) {
  StepRecord rec;
  rec.gap = s.walls.gap();
  const bool friction = in.law.friction();
  const bool capped = in.maxDisplacement > 0;
  if (friction && capped)
    stepT<true, true>(s, nl, boundary, in, rec);
  else if (friction)
    stepT<true, false>(s, nl, boundary, in, rec);
  else if (capped)
    stepT<false, true>(s, nl, boundary, in, rec);
  else
    stepT<false, false>(s, nl, boundary, in, rec);
  if (boundary) boundary->advance(s, in.dt);
  s.time += in.dt;
  ++s.step;
  return rec;
}

}  // namespace shearlab
