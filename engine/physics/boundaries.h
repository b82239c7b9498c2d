// Boundary conditions behind one small interface. RoughWalls: bottom strip of grains at rest,
// top strip driven along x at U = gamma_dot H and free along y under the imposed pressure,
//   eta_w dy_t/dt = F_y(grains -> top wall) - p L_x.
// (Lees-Edwards with a barostat will be the second implementation.)
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/physics/state.h"

namespace shearlab {

// Total contact force on each wall from the grains, for one step.
struct WallForces {
  double topX = 0, topY = 0, bottomX = 0, bottomY = 0;
};

class Boundary {
 public:
  virtual ~Boundary() = default;
  // Height where the affine flow V^a = gamma_dot (y - origin) vanishes.
  virtual double affineOrigin(const State& s) const = 0;
  // After the force pass: wall forces of this step, and the boundary velocities they imply.
  virtual WallForces imposeVelocities(State& s, double gammaDot) = 0;
  // Power injected into the grains by the boundaries this step (P_ext).
  virtual double externalPower(const State& s, const WallForces& f) const = 0;
  // Advance the boundary's own coordinates by one step (grains are moved by the integrator).
  virtual void advance(State& s, double dt) = 0;
  // Particle order changed (neighbour rebuild): refresh any index lists.
  virtual void reindex(const State& s) = 0;
  // The grains imposeVelocities drives at (topVx, topVy), as of the last reindex.
  virtual const std::vector<int32_t>& drivenGrains() const = 0;
};

class RoughWalls final : public Boundary {
 public:
  explicit RoughWalls(double pressure) : pressure_(pressure) {}
  double affineOrigin(const State& s) const override { return s.walls.yBottom; }
  WallForces imposeVelocities(State& s, double gammaDot) override;
  double externalPower(const State& s, const WallForces& f) const override;
  void advance(State& s, double dt) override;
  void reindex(const State& s) override;
  const std::vector<int32_t>& drivenGrains() const override { return top_; }
  // The top wall's drag, wall_drag * eta0 c_d N_topwall.
  static double topWallDrag(double wallDragFactor, size_t topGrains);
  double pressure() const { return pressure_; }
  size_t topGrains() const { return top_.size(); }  // as of the last reindex

 private:
  double pressure_;
  std::vector<int32_t> top_, bottom_;
};

}  // namespace shearlab
