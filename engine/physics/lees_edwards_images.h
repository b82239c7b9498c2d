// Lees-Edwards images (docs/physics.md): the box [0, Lx) x [0, H) is periodic in x, and its
// copy one box up sits at y + H shifted along x by the offset (s.walls.topShift, the
// accumulated integral of gamma_dot H dt) and moves at (U, dH/dt) = (s.walls.topVx,
// s.walls.topVy) relative to the box. The affine flow is V^a = gamma_dot y e_x (origin y = 0).
// A disk leaving through the top comes back at the bottom with x - offset and v - (U, dH/dt).
#pragma once
#include <cmath>

#include "engine/physics/state.h"
#include "engine/run/snapshot.h"

namespace shearlab {

// Shifts the offset into [-Lx/2, Lx/2) and every disk into [0, H) (x, vx, vy with it). Done
// only at neighbour rebuilds, so pair images stay fixed in between.
void wrapLeesEdwards(State& s);

// The snapshot's disks wrapped into the box (x, vx with them), its bulk the whole box.
void wrapSnapshotLeesEdwards(Snapshot& snap);

// Which y image of j is nearest i (-1, 0, +1 boxes up), and the pair vector through it.
struct ShearedImage {
  int imageY;
  int imageX;  // after the shift: dx = x_j - x_i + imageY offset + imageX Lx
  double dx, dy;
};
inline ShearedImage nearestShearedImage(double dx, double dy, double Lx, double H, double offset) {
  ShearedImage m;
  m.imageY = static_cast<int>(-std::round(dy / H));
  m.dy = dy + m.imageY * H;
  const double sx = dx + m.imageY * offset;
  m.imageX = static_cast<int>(-std::round(sx / Lx));
  m.dx = sx + m.imageX * Lx;
  return m;
}

}  // namespace shearlab
