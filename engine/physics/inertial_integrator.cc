#include "engine/physics/inertial_integrator.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/disk_move.h"
#include "engine/physics/drag.h"
#include "engine/physics/inertia.h"

namespace shearlab {
namespace {

// Adds the dashpot -c_n u_N n (on j; the opposite on i) of every contact between two free
// disks to the forces, with u_N from the stored (previous half-step) velocities and this
// step's normal; the per-pair forces stay in `dashpot` for the dissipation once the new
// velocities exist. Contacts with wall grains stay elastic: the top wall is massless and
// follows its forces at once (eta_w dy_t/dt = F_y - p L_x), so an explicit dashpot on it feeds
// its last velocity back with a gain sum c_n / eta_w, far above 1 for heavy disks (rho = 1e4:
// c_n ~ 600 per contact against eta_w ~ 1000 for the whole wall): the wall's velocity
// alternates and the dashpots pump energy in (D_coll < 0 was measured).
void addDashpots(State& s, const NeighborList& nl, double kn, const InertialMaterial& mat,
                 std::vector<double>& dashpot) {
  Particles& p = s.p;
  dashpot.assign(nl.pairs.size(), 0.0);
  if (!(mat.restitution < 1.0)) return;
  const double zeta = dampingRatio(mat.restitution);
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (!(pk.fn > 0)) continue;
      const size_t j = static_cast<size_t>(pk.partner);
      if (!p.isFree(i) || !p.isFree(j)) continue;
      const double mi = diskMass(mat.density, p.R[i]), mj = diskMass(mat.density, p.R[j]);
      const double uN = (p.vx[j] - p.vx[i]) * pk.nx + (p.vy[j] - p.vy[i]) * pk.ny;
      const double f = -normalDamping(zeta, kn, reducedMass(mi, mj)) * uN;
      dashpot[k] = f;
      p.fx[j] += f * pk.nx, p.fy[j] += f * pk.ny;
      p.fx[i] -= f * pk.nx, p.fy[i] -= f * pk.ny;
    }
}

// -sum u_N f over the dashpots with the new velocities: the same pairing of force and velocity
// as the lagged contact power of the springs, so the per-step identity closes exactly.
double dashpotDissipation(const State& s, const NeighborList& nl,
                          const std::vector<double>& dashpot) {
  const Particles& p = s.p;
  double d = 0;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      if (dashpot[k] == 0) continue;
      const PairState& pk = nl.pairs[k];
      const size_t j = static_cast<size_t>(pk.partner);
      const double uN = (p.vx[j] - p.vx[i]) * pk.nx + (p.vy[j] - p.vy[i]) * pk.ny;
      d -= uN * dashpot[k];
    }
  return d;
}

}  // namespace

StepRecord InertialExplicit::step(State& s, NeighborList& nl, Boundary* boundary,
                                  const StepInputs& in) {
  StepRecord rec;
  rec.gap = s.walls.gap();
  computeContactForces(s, nl, in.law, laggedDt(in), in.previousValid, rec.previousContacts,
                       in.threads, nullptr, in.pairPass);
  addDashpots(s, nl, in.law.kn, material_, dashpot_);
  const AffineFlow flow = applyBoundary(s, boundary, in, rec);

  Particles& p = s.p;
  const double dt = in.dt, cd = material_.dragScale * translationalDrag(), wa = flow.omega();
  const bool friction = in.law.friction();
  // The first shear step starts from the affine flow V^a, omega^a rather than from the
  // prepared packing's rest: heavy disks at rest are rammed by the top wall starting at U at
  // once (rho = 1e5 at J = 1e-3 overlapped 0.2 D within 0.05 strain). Only the inertial memory
  // term uses it; the contacts saw the stored velocities, as in the overdamped step.
  const bool fromAffine = material_.startOnAffineFlow;
  const double sinceBuild = s.time + dt - nl.time0;
  const double affineShift = flow.gammaDot * sinceBuild;
  double dvisc = 0, dK = 0, dInt = 0, maxDisp2 = 0;
  double maxU2 = 0, maxSpin2 = 0;  // squared non-affine speed and R domega (the adaptive step)
  for (size_t i = 0; i < p.size(); ++i) {
    const uint8_t kind = p.kind[i];
    double vx = 0, vy = 0, w = 0;
    if (kind == static_cast<uint8_t>(Kind::Free)) {
      const double R = p.R[i];
      const double m = diskMass(material_.density, R), a = m / dt;
      const double vax = flow.vx(p.y[i]), vay = flow.vy(p.y[i]);
      const double vx0 = fromAffine ? vax : p.vx[i], vy0 = fromAffine ? vay : p.vy[i];
      vx = (a * vx0 + p.fx[i] + cd * vax) / (a + cd);
      vy = (a * vy0 + p.fy[i] + cd * vay) / (a + cd);
      dvisc += cd * (vx * (vx - vax) + vy * (vy - vay));
      dK += 0.5 * m * ((vx * vx + vy * vy) - (vx0 * vx0 + vy0 * vy0));
      dInt += 0.5 * a * ((vx - vx0) * (vx - vx0) + (vy - vy0) * (vy - vy0));
      maxU2 = std::max(maxU2, (vx - vax) * (vx - vax) + (vy - vay) * (vy - vay));
      if (friction) {
        const double inertia = diskMomentOfInertia(material_.density, R), b = inertia / dt;
        const double cr = material_.dragScale * rotationalDrag(R), w0 = fromAffine ? wa : p.w[i];
        w = (b * w0 + p.tq[i] + cr * wa) / (b + cr);
        dvisc += cr * w * (w - wa);
        dK += 0.5 * inertia * (w * w - w0 * w0);
        dInt += 0.5 * b * (w - w0) * (w - w0);
        maxSpin2 = std::max(maxSpin2, R * R * (w - wa) * (w - wa));
      } else {
        w = wa;  // no torques at all: the disks turn with the flow, as in the overdamped step
      }
    } else if (kind == static_cast<uint8_t>(Kind::TopWall)) {
      vx = s.walls.topVx, vy = s.walls.topVy;
    }
    maxDisp2 = std::max(maxDisp2, moveDisk(p, i, vx, vy, w, dt, nl, affineShift, flow.origin));
  }
  rec.D_visc = dvisc;
  rec.kineticChange = dK;
  rec.D_int = dInt;
  rec.maxDisp2 = maxDisp2;
  rec.maxSpeed = std::sqrt(maxU2) + std::sqrt(maxSpin2);
  rec.D_coll = dashpotDissipation(s, nl, dashpot_);
  if (boundary) boundary->advance(s, dt);
  s.time += dt;
  ++s.step;
  return rec;
}

}  // namespace shearlab
