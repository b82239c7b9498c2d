// The last part of every integrator's step: store a disk's velocities, move it, and measure how
// far it has moved from where the neighbour list was built, net of the affine flow since then
// (the list is rebuilt when that exceeds half its skin).
#pragma once

#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"

namespace shearlab {

// Returns the squared non-affine displacement since the list was built; affineShift is
// gamma_dot times the time since the build.
inline double moveDisk(Particles& p, size_t i, double vx, double vy, double w, double dt,
                       const NeighborList& nl, double affineShift, double flowOrigin) {
  p.vx[i] = vx;
  p.vy[i] = vy;
  p.w[i] = w;
  p.x[i] += vx * dt;
  p.y[i] += vy * dt;
  p.theta[i] += w * dt;
  const double dx = p.x[i] - nl.x0[i] - affineShift * (nl.y0[i] - flowOrigin);
  const double dy = p.y[i] - nl.y0[i];
  return dx * dx + dy * dy;
}

}  // namespace shearlab
