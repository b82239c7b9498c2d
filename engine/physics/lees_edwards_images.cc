#include "engine/physics/lees_edwards_images.h"

namespace shearlab {

void wrapLeesEdwards(State& s) {
  WallState& w = s.walls;
  w.topShift -= s.Lx * std::round(w.topShift / s.Lx);
  const double H = w.gap();
  Particles& p = s.p;
  for (size_t i = 0; i < p.size(); ++i) {
    const double k = std::floor((p.y[i] - w.yBottom) / H);
    if (k == 0) continue;
    p.y[i] -= k * H;
    p.x[i] -= k * w.topShift;
    p.vx[i] -= k * w.topVx;
    p.vy[i] -= k * w.topVy;
    if (p.y[i] - w.yBottom >= H) p.y[i] -= H, p.x[i] -= w.topShift;  // floor round-off
  }
}

void wrapSnapshotLeesEdwards(Snapshot& snap) {
  snap.leesEdwards = true;
  const double H = snap.yTop - snap.yBottom, Lx = snap.Lx;
  const double offset = snap.topShift - Lx * std::floor(snap.topShift / Lx);
  const double U = snap.gammaDot * H;
  for (size_t i = 0; i < snap.size(); ++i) {
    const double k = std::floor((snap.y[i] - snap.yBottom) / H);
    if (k == 0) continue;
    snap.y[i] -= k * H;
    snap.x[i] -= k * offset;
    snap.x[i] -= Lx * std::floor(snap.x[i] / Lx);
    snap.vx[i] -= k * U;
  }
  snap.bulkLo = snap.yBottom;
  snap.bulkHi = snap.yTop;
}

}  // namespace shearlab
