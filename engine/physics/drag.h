// Stokes drag about the affine shear flow: V^a(y) = gamma_dot (y - y_b) x, omega^a = -gamma_dot/2.
//   F^v = -eta0 c_d (V - V^a),  tau^v = -(4/3) eta0 c_d R^2 (omega - omega^a).
#pragma once
#include "engine/scene/scene.h"

namespace shearlab {

struct AffineFlow {
  double gammaDot = 0;
  double origin = 0;    // y_b
  double dilation = 0;  // (dH/dt) / H: nonzero only while the start-up pre-shear runs
  double vx(double y) const { return gammaDot * (y - origin); }
  double vy(double y) const { return dilation * (y - origin); }
  double omega() const { return -0.5 * gammaDot; }
};

inline constexpr double translationalDrag() {
  return kViscosity * kDragCoefficient;
}
inline double rotationalDrag(double R) {
  return (4.0 / 3.0) * kViscosity * kDragCoefficient * R * R;
}

}  // namespace shearlab
