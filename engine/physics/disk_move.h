// The last part of every integrator's step: store a disk's velocities, move it, and measure how
// far it has moved from where the neighbour list was built, net of the affine flow since then
// (the list is rebuilt when that exceeds half its skin).
#pragma once

#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"

namespace shearlab {

// The arrays a move touches, held in restrict pointers so that a row's loop keeps them in
// registers instead of reloading them from the vectors after every store.
class DiskMotion {
 public:
  // affineShift: gamma_dot times the time since the list was built.
  DiskMotion(Particles& p, const NeighborList& nl, double affineShift, double flowOrigin)
      : x_(p.x.data()),
        y_(p.y.data()),
        vx_(p.vx.data()),
        vy_(p.vy.data()),
        w_(p.w.data()),
        theta_(p.theta.data()),
        x0_(nl.x0.data()),
        y0_(nl.y0.data()),
        affineShift_(affineShift),
        origin_(flowOrigin) {}
  double y(size_t i) const { return y_[i]; }  // read y only through here while moving
  // Stores i's velocities, moves it over dt, and returns its squared non-affine displacement
  // since the list was built.
  double move(size_t i, double vx, double vy, double w, double dt) const {
    vx_[i] = vx;
    vy_[i] = vy;
    w_[i] = w;
    const double x = x_[i] + vx * dt, y = y_[i] + vy * dt;
    x_[i] = x;
    y_[i] = y;
    theta_[i] += w * dt;
    const double dx = x - x0_[i] - affineShift_ * (y0_[i] - origin_);
    const double dy = y - y0_[i];
    return dx * dx + dy * dy;
  }

 private:
  double* __restrict x_;
  double* __restrict y_;
  double* __restrict vx_;
  double* __restrict vy_;
  double* __restrict w_;
  double* __restrict theta_;
  const double* __restrict x0_;
  const double* __restrict y0_;
  double affineShift_, origin_;
};

// One disk's move (DiskMotion::move).
inline double moveDisk(Particles& p, size_t i, double vx, double vy, double w, double dt,
                       const NeighborList& nl, double affineShift, double flowOrigin) {
  return DiskMotion(p, nl, affineShift, flowOrigin).move(i, vx, vy, w, dt);
}

}  // namespace shearlab
