#include "synthetic_snapshot.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace shearlab::bench {

Snapshot syntheticSnapshot(int N, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  Snapshot s;
  s.scene = "synthetic";
  s.phase = Phase::Shear;
  s.gammaDot = 0.01;
  s.strain = 1;
  s.mu_p = 0.5;
  std::vector<double> R(N);
  double area = 0;
  for (auto& r : R) r = 0.4 + 0.2 * unit(rng), area += M_PI * r * r;
  const double side = std::sqrt(area / 0.8);
  s.Lx = side, s.yBottom = 0.5, s.yTop = side + 0.5;
  auto add = [&](double x, double y, double r, uint8_t kind) {
    s.x.push_back(x), s.y.push_back(y), s.R.push_back(r), s.kind.push_back(kind);
    const double affine = s.gammaDot * (y - s.yBottom);
    s.vx.push_back(affine + (kind ? 0 : s.gammaDot * (2 * unit(rng) - 1)));
    s.vy.push_back(kind ? 0 : s.gammaDot * (2 * unit(rng) - 1));
    s.w.push_back(-s.gammaDot / 2 + (kind ? 0 : s.gammaDot * (2 * unit(rng) - 1)));
    s.theta.push_back(2 * M_PI * unit(rng));
  };
  for (double x = 0.5; x < side; x += 1.0) add(x, 0, 0.5, 1), add(x, side + 1, 0.5, 2);
  for (int i = 0; i < N; ++i) add(side * unit(rng), 0.5 + side * unit(rng), R[i], 0);

  // Overlapping pairs through a cell list of cell size 1.2 (the largest diameter).
  const int cells = std::max(1, int(side / 1.2));
  const double cell = side / cells;
  std::vector<std::vector<int>> grid(size_t(cells) * (cells + 2));
  auto cellOf = [&](size_t i) {
    const int cx = std::min(cells - 1, int(s.x[i] / cell));
    const int cy = std::clamp(int((s.y[i] + cell) / cell), 0, cells + 1);
    return std::pair<int, int>(cx, cy);
  };
  for (size_t i = 0; i < s.size(); ++i) {
    auto [cx, cy] = cellOf(i);
    grid[size_t(cy) * cells + cx].push_back(int(i));
  }
  for (size_t i = 0; i < s.size(); ++i) {
    auto [cx, cy] = cellOf(i);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int ny = cy + dy;
        if (ny < 0 || ny > cells + 1) continue;
        for (int j : grid[size_t(ny) * cells + (cx + dx + cells) % cells]) {
          if (j <= int(i)) continue;
          double ddx = s.x[j] - s.x[i];
          ddx -= s.Lx * std::round(ddx / s.Lx);
          const double ddy = s.y[j] - s.y[i], d = std::hypot(ddx, ddy);
          if (d >= s.R[i] + s.R[j] || d == 0) continue;
          const double fn = -std::log(1 - unit(rng));  // exponential force distribution
          const bool sliding = unit(rng) < 0.25;
          s.contacts.push_back({int32_t(i), int32_t(j), fn, sliding ? 0.5 * fn : 0.2 * fn, ddx / d,
                                ddy / d, sliding});
        }
      }
  }
  Sample m;
  m.strain = s.strain, m.mu = 0.4, m.phi = 0.8, m.J = 0.01, m.chi = 0.3;
  s.latest = m;
  return s;
}

}  // namespace shearlab::bench
