#include "engine/physics/integrators.h"

#include <algorithm>
#include <cmath>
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
};

template <bool Friction, bool Capped>
void integrateRow(State& s, const NeighborList& nl, const AffineFlow& flow, double dt, double cap,
                  double sinceBuild, int32_t begin, int32_t end, RowResult& out) {
  Particles& p = s.p;
  const double invDrag = 1.0 / translationalDrag();
  const double cd = translationalDrag();
  const double wa = flow.omega();
  const double topVx = s.walls.topVx, topVy = s.walls.topVy;
  const double affineShift = flow.gammaDot * sinceBuild;
  double dvisc = 0, maxDisp2 = 0, maxU2 = 0, maxSpin2 = 0;
  for (int32_t i = begin; i < end; ++i) {
    const uint8_t kind = p.kind[i];
    double vx, vy, w;
    if (kind == static_cast<uint8_t>(Kind::Free)) {
      const double vax = flow.vx(p.y[i]);
      double ux = p.fx[i] * invDrag, uy = p.fy[i] * invDrag;  // non-affine velocity
      if (Capped) {
        const double u = std::sqrt(ux * ux + uy * uy) * dt;
        if (u > cap) ux *= cap / u, uy *= cap / u;
      }
      vx = vax + ux;
      vy = flow.vy(p.y[i]) + uy;
      maxU2 = std::max(maxU2, ux * ux + uy * uy);
      const double Ri = p.R[i];
      if (Friction) {
        double dw = p.tq[i] / rotationalDrag(Ri);
        if (Capped && std::abs(dw) * Ri * dt > cap) dw = std::copysign(cap / (Ri * dt), dw);
        maxSpin2 = std::max(maxSpin2, Ri * Ri * dw * dw);
        w = wa + dw;
        dvisc += cd * (vx * ux + vy * uy + (4.0 / 3.0) * Ri * Ri * w * dw);
      } else {
        w = wa;
        dvisc += cd * (vx * ux + vy * uy);
      }
    } else if (kind == static_cast<uint8_t>(Kind::TopWall)) {
      vx = topVx, vy = topVy, w = 0;
    } else {
      vx = 0, vy = 0, w = 0;
    }
    maxDisp2 = std::max(maxDisp2, moveDisk(p, i, vx, vy, w, dt, nl, affineShift, flow.origin));
  }
  out.dvisc = dvisc;
  out.maxDisp2 = maxDisp2;
  out.maxU2 = maxU2;
  out.maxSpin2 = maxSpin2;
}

template <bool Friction, bool Capped>
void integrateAll(State& s, const NeighborList& nl, const AffineFlow& flow, double dt, double cap,
                  int threads, StepRecord& rec) {
  const int rows = static_cast<int>(nl.rows());
  std::vector<RowResult> row(rows);
  const double sinceBuild = s.time + dt - nl.time0;
  ThreadTeam::run(threads, [&](int t, int T) {  // each row's result is its own: any split
    const auto [first, last] = ThreadTeam::share(rows, t, T);
    for (int r = first; r < last; ++r)
      integrateRow<Friction, Capped>(s, nl, flow, dt, cap, sinceBuild, nl.rowStart[r],
                                     nl.rowStart[r + 1], row[r]);
  });
  double maxU2 = 0, maxSpin2 = 0;
  for (const auto& r : row) {
    rec.D_visc += r.dvisc;
    rec.maxDisp2 = std::max(rec.maxDisp2, r.maxDisp2);
    maxU2 = std::max(maxU2, r.maxU2);
    maxSpin2 = std::max(maxSpin2, r.maxSpin2);
  }
  rec.maxSpeed = std::sqrt(maxU2) + std::sqrt(maxSpin2);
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
  computeContactForces(s, nl, in.law, laggedDt(in), in.previousValid, rec.previousContacts,
                       in.threads);
  if (in.sedimentation) applySedimentation(s, *in.sedimentation);
  const AffineFlow flow = applyBoundary(s, boundary, in, rec);
  const bool friction = in.law.friction();
  const bool capped = in.maxDisplacement > 0;
  if (friction && capped)
    integrateAll<true, true>(s, nl, flow, in.dt, in.maxDisplacement, in.threads, rec);
  else if (friction)
    integrateAll<true, false>(s, nl, flow, in.dt, 0, in.threads, rec);
  else if (capped)
    integrateAll<false, true>(s, nl, flow, in.dt, in.maxDisplacement, in.threads, rec);
  else
    integrateAll<false, false>(s, nl, flow, in.dt, 0, in.threads, rec);
  if (boundary) boundary->advance(s, in.dt);
  s.time += in.dt;
  ++s.step;
  return rec;
}

}  // namespace shearlab
