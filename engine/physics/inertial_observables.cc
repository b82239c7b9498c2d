#include "engine/physics/inertial_observables.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/inertia.h"

namespace shearlab {

KineticEnergy kineticEnergy(const State& s, double density, bool friction, double gammaDot,
                            double yOrigin, double dt) {
  const Particles& p = s.p;
  const double wa = -0.5 * gammaDot;
  KineticEnergy e;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    const double m = diskMass(density, p.R[i]);
    const double y = p.y[i] - p.vy[i] * dt;  // where the velocity was computed
    const double ux = p.vx[i] - gammaDot * (y - yOrigin);
    e.total += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    e.nonAffine += 0.5 * m * (ux * ux + p.vy[i] * p.vy[i]);
    if (friction) {
      const double inertia = diskMomentOfInertia(density, p.R[i]), dw = p.w[i] - wa;
      e.total += 0.5 * inertia * p.w[i] * p.w[i];
      e.nonAffine += 0.5 * inertia * dw * dw;
    }
  }
  return e;
}

void measureInertial(const SampleInputs& in, const IntervalSums& iv, Sample& out) {
  const State& s = *in.state;
  const double steps = static_cast<double>(std::max<int64_t>(1, iv.steps));
  out.I = in.gammaDot * std::sqrt(in.density / out.p);  // D = 1
  out.St = out.I * out.I / out.J;
  const KineticEnergy e =
      kineticEnergy(s, in.density, in.friction, in.gammaDot, s.walls.yBottom, in.dt);
  out.E_kin = e.total;
  out.E_kin_na = e.nonAffine;
  out.dEkin_dt = iv.kineticRate / steps;
  out.D_coll = iv.D_coll / steps;
  out.D_int = iv.D_int / steps;
  out.Dt_coll = out.D_coll / (out.Omega * out.p * in.gammaDot);
  // D_normal + D_int is the rate of change of the leapfrog's (shadow) elastic energy, ~0 on
  // average like D_normal in the overdamped balance: both stay out of the residual.
  out.energy_residual =
      std::abs(out.P_ext - out.D_visc - out.D_slid - out.D_roll - out.D_coll - out.dEkin_dt) /
      out.P_ext;
}

}  // namespace shearlab
