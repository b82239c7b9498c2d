#include "engine/physics/boundaries.h"

#include "engine/scene/scene.h"

namespace shearlab {

double RoughWalls::topWallDrag(double wallDragFactor, size_t topGrains) {
  return wallDragFactor * kViscosity * kDragCoefficient * static_cast<double>(topGrains);
}

void RoughWalls::reindex(const State& s) {
  top_.clear();
  bottom_.clear();
  for (size_t i = 0; i < s.p.size(); ++i) {
    if (s.p.kind[i] == static_cast<uint8_t>(Kind::TopWall)) top_.push_back(static_cast<int32_t>(i));
    if (s.p.kind[i] == static_cast<uint8_t>(Kind::BottomWall))
      bottom_.push_back(static_cast<int32_t>(i));
  }
}

WallForces RoughWalls::imposeVelocities(State& s, double gammaDot) {
  WallForces f;
  for (int32_t i : top_) f.topX += s.p.fx[i], f.topY += s.p.fy[i];
  for (int32_t i : bottom_) f.bottomX += s.p.fx[i], f.bottomY += s.p.fy[i];
  s.walls.topVx = gammaDot * s.walls.gap();
  s.walls.topVy = (f.topY - pressure_ * s.Lx) / s.walls.drag;
  return f;
}

double RoughWalls::externalPower(const State& s, const WallForces& f) const {
  // Force of the top wall on the grains is -f.top; the bottom wall is at rest.
  return -(s.walls.topVx * f.topX + s.walls.topVy * f.topY);
}

void RoughWalls::advance(State& s, double dt) {
  s.walls.yTop += s.walls.topVy * dt;
  s.walls.topShift += s.walls.topVx * dt;
}

}  // namespace shearlab
