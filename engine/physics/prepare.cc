#include "engine/physics/prepare.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "engine/physics/boundaries.h"
#include "engine/physics/wall_strips.h"

namespace shearlab {
namespace {

constexpr double kPackedPhi = 0.8;  // typical packing fraction of a settled polydisperse pile

struct Layout {
  int columns;
  double dx, dy;
};

// Hexagonal-ish lattice rows tiling Lx whose sites are at least `minDistance` apart.
Layout latticeFor(double Lx, double areaPerSite, double minDistance) {
  double spacing = std::max(std::sqrt(2.0 * areaPerSite / std::sqrt(3.0)), 0.0);
  int columns = std::max(1, static_cast<int>(std::floor(Lx / std::max(spacing, minDistance))));
  const double dx = Lx / columns;
  double dy = areaPerSite / dx;
  if (minDistance > 0) {
    const double rowGap = std::sqrt(std::max(0.0, minDistance * minDistance - 0.25 * dx * dx));
    dy = std::max({dy, rowGap, 0.5 * minDistance});
  }
  return {columns, dx, dy};
}

void addGrain(Particles& p, double x, double y, double d, Kind kind) {
  const size_t k = p.size();
  p.resize(k + 1);
  p.x[k] = x;
  p.y[k] = y;
  p.R[k] = 0.5 * d;
  p.kind[k] = static_cast<uint8_t>(kind);
  p.id[k] = static_cast<int32_t>(k);
}

// Keeps grains with keep[i], numbering free grains first (0..N-1, bottom to top), then walls.
void compact(Particles& p, const std::vector<uint8_t>& keep) {
  std::vector<int32_t> order;
  for (size_t i = 0; i < p.size(); ++i)
    if (keep[i]) order.push_back(static_cast<int32_t>(i));
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const bool fa = p.isFree(a), fb = p.isFree(b);
    if (fa != fb) return fa;
    return p.y[a] < p.y[b];
  });
  p.permute(order);
  for (size_t i = 0; i < p.size(); ++i) p.id[i] = static_cast<int32_t>(i);
}

}  // namespace

double expectedDiskArea(const Scene& s) {
  if (s.size_distribution == SizeDistribution::Bidisperse) {
    const double f = s.large_fraction, r = s.size_ratio;
    const double small = 1.0 / (1 - f + f * r);
    return 0.25 * M_PI * small * small * (1 - f + f * r * r);
  }
  const double a = s.d_min, b = s.d_max, scale = 2.0 / (a + b);
  return 0.25 * M_PI * scale * scale * (a * a + a * b + b * b) / 3.0;
}

double largestDiameter(const Scene& s) {
  if (s.size_distribution == SizeDistribution::Bidisperse) {
    const double f = s.large_fraction, r = s.size_ratio;
    return r / (1 - f + f * r);
  }
  return 2.0 * s.d_max / (s.d_min + s.d_max);
}

double boxWidth(const Scene& s) {
  if (s.Lx > 0) return s.Lx;
  return std::sqrt(s.aspect * static_cast<double>(s.N) * expectedDiskArea(s) / kPackedPhi);
}

size_t grainsPerWall(const Scene& s, double Lx) {
  return static_cast<size_t>(std::ceil(s.wall_thickness * Lx * kPackedPhi / expectedDiskArea(s)));
}

void checkBuildable(const Scene& s) {
  const double Lx = boxWidth(s);
  const double dMax = largestDiameter(s);
  const double minLx = std::max(6.0, 2.0 * (2.0 * dMax + s.skin));
  const double gap = static_cast<double>(s.N) * expectedDiskArea(s) / (kPackedPhi * Lx);
  std::ostringstream m;
  m.precision(3);
  if (s.boundary == BoundaryKind::LeesEdwards) {  // images in x and y must not meet twice
    const double H = static_cast<double>(s.N) * expectedDiskArea(s) / (directStartPhi(s) * Lx);
    if (std::min(Lx, H) < minLx) {
      m << "cannot build a Lees-Edwards box: it is " << Lx << " x " << H << " D (N = " << s.N
        << ") but both sides must be at least " << minLx << " D; raise 'N'";
      throw SceneError(m.str());
    }
    return;
  }
  if (Lx < minLx) {
    m << "cannot build rough walls: the box is " << Lx << " D wide (N = " << s.N;
    if (s.Lx > 0)
      m << ", Lx given";
    else
      m << ", aspect = " << s.aspect;
    m << ") but must be at least " << minLx << " D; raise 'N' (at least ~"
      << std::ceil(minLx * minLx * kPackedPhi / expectedDiskArea(s))
      << " for a square box), 'aspect' or 'Lx'";
    throw SceneError(m.str());
  }
  if (gap < 2.0) {
    m << "cannot build rough walls: N = " << s.N << " disks fill a gap of only " << gap
      << " D in a box " << Lx << " D wide; at least 2 D are needed: raise 'N' or lower "
      << (s.Lx > 0 ? "'Lx'" : "'aspect'");
    throw SceneError(m.str());
  }
}

std::vector<double> drawDiameters(const Scene& s, size_t n, Rng& rng) {
  std::vector<double> d(n);
  if (s.size_distribution == SizeDistribution::Bidisperse) {
    const double f = s.large_fraction;
    const double small = 1.0 / (1 - f + f * s.size_ratio);
    const size_t large = static_cast<size_t>(std::llround(f * static_cast<double>(n)));
    for (size_t i = 0; i < n; ++i) d[i] = i < large ? small * s.size_ratio : small;
    for (size_t i = n; i > 1; --i) std::swap(d[i - 1], d[rng.below(i)]);  // Fisher-Yates
    return d;
  }
  for (auto& v : d) v = rng.uniform(s.d_min, s.d_max);
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(n);
  for (auto& v : d) v /= mean;  // mean diameter is the unit of length
  return d;
}

void placeForSedimentation(State& st, const Scene& s, Rng& rng) {
  st.Lx = boxWidth(s);
  const double Lx = st.Lx;
  const size_t wall = grainsPerWall(s, Lx);
  const size_t total = static_cast<size_t>(s.N) + 3 * wall + 10;
  const auto d = drawDiameters(s, total, rng);
  const double rMax = 0.5 * *std::max_element(d.begin(), d.end());
  const double gap = 0.01;
  // Rows packed tightly along x, each disk dropped straight down onto the pile (no rolling):
  // a loose pile without overlaps that gravity only has to settle, not to build.
  const int bins = std::max(1, static_cast<int>(Lx / (2 * rMax + gap)));
  const double binWidth = Lx / bins;
  std::vector<std::vector<int32_t>> binned(bins);
  st.p = Particles{};
  size_t next = 0;
  while (next < total) {
    const double x0 = rng.uniform(0, Lx);
    double x = x0;
    const size_t rowFirst = next;
    while (next < total) {
      const double R = 0.5 * d[next];
      if (next > rowFirst) {
        const double prevR = st.p.R.back();
        x += prevR + R + gap;
        const double firstR = st.p.R[rowFirst];
        if (x + R + firstR + gap > x0 + Lx) break;  // would overlap the row's first disk
      }
      const double xw = x - Lx * std::floor(x / Lx);
      double y = R;  // the floor
      const int b = std::min(bins - 1, static_cast<int>(xw / binWidth));
      for (int db = -1; db <= 1; ++db) {
        const auto& cand = binned[(b + db + bins) % bins];
        const size_t from = cand.size() > 12 ? cand.size() - 12 : 0;
        for (size_t c = from; c < cand.size(); ++c) {
          const int32_t j = cand[c];
          double dx = st.p.x[j] - xw;
          dx -= Lx * std::round(dx / Lx);
          const double reach = R + st.p.R[j] + gap;
          if (std::abs(dx) < reach) y = std::max(y, st.p.y[j] + std::sqrt(reach * reach - dx * dx));
        }
      }
      addGrain(st.p, xw, y, d[next], Kind::Free);
      binned[b].push_back(static_cast<int32_t>(next));
      ++next;
    }
  }
  st.nFree = static_cast<int64_t>(total);
}

double sedimentationGravity(const Scene& s, const State& st) {
  double area = 0;
  for (double r : st.p.R) area += M_PI * r * r;
  // Weight per unit length g * area / Lx is carried by ~one bottom grain per unit length.
  return s.sediment_overlap * s.kn() * st.Lx / area;
}

void buildWallsFromSediment(State& st, const Scene& s) {
  Particles& p = st.p;
  std::vector<int32_t> byHeight(p.size());
  std::iota(byHeight.begin(), byHeight.end(), 0);
  std::stable_sort(byHeight.begin(), byHeight.end(),
                   [&](int32_t a, int32_t b) { return p.y[a] < p.y[b]; });
  const double yLow = p.y[byHeight.front()];
  size_t k = 0;
  while (k < byHeight.size() && p.y[byHeight[k]] < yLow + s.wall_thickness)
    p.kind[byHeight[k++]] = static_cast<uint8_t>(Kind::BottomWall);
  const size_t firstFree = k;
  if (byHeight.size() - firstFree < static_cast<size_t>(s.N) + 1)
    throw SceneError("sedimented pile holds too few grains for N free disks and a top wall");
  k += static_cast<size_t>(s.N);
  const double yCut = p.y[byHeight[k - 1]] + 1e-12;
  size_t top = 0, spare = 0;
  std::vector<uint8_t> keep(p.size(), 1);
  for (; k < byHeight.size(); ++k) {
    const int32_t i = byHeight[k];
    if (p.y[i] <= yCut + s.wall_thickness) {
      p.kind[i] = static_cast<uint8_t>(Kind::TopWall);
      ++top;
    } else {
      keep[i] = 0;
      ++spare;
    }
  }
  if (top < grainsPerWall(s, st.Lx) / 2 || spare == 0)
    throw SceneError("sedimented pile is too short to build a complete top wall");
  compact(p, keep);
  st.nFree = s.N;
}

double estimatedFlowPhi(double J, double mu_p) {
  const double rough = mu_p / (mu_p + 0.5);
  return 0.84 - 0.05 * rough - (0.6 + 0.9 * rough) * std::pow(J, 0.577);
}

double directStartPhi(const Scene& s) {
  if (s.initial_phi > 0) return s.initial_phi;
  return std::clamp(estimatedFlowPhi(s.J, s.mu_p) - 0.01, 0.45, 0.8);
}

void placeDirect(State& st, const Scene& s, Rng& rng) {
  st.Lx = boxWidth(s);
  const double area = expectedDiskArea(s);
  const double phi = directStartPhi(s);
  const Layout freeGrid = latticeFor(st.Lx, area / phi, 0.0);
  const auto bottom = sedimentedStrip(s, st.Lx, rng);
  const auto top = sedimentedStrip(s, st.Lx, rng);
  auto highest = [](const std::vector<StripGrain>& strip) {
    double h = -INFINITY;
    for (const auto& g : strip) h = std::max(h, g.y + g.R);
    return h;
  };
  st.p = Particles{};
  for (const auto& g : bottom) addGrain(st.p, g.x, g.y, 2 * g.R, Kind::BottomWall);
  // Free disks between the bottom strip's highest bump and the top strip's lowest one, at phi
  // over that height (the valleys between the bumps make the start a little looser still).
  const double freeLo = highest(bottom);
  const double height = static_cast<double>(s.N) * area / (phi * st.Lx);
  const auto d = drawDiameters(s, static_cast<size_t>(s.N), rng);
  if (s.initial_layout == InitialLayout::Lattice) {
    const double dy = height / std::ceil(static_cast<double>(s.N) / freeGrid.columns);
    for (int64_t k = 0; k < s.N; ++k) {
      const int64_t r = k / freeGrid.columns, c = k % freeGrid.columns;
      const double jx = rng.uniform(-0.1, 0.1) * freeGrid.dx, jy = rng.uniform(-0.1, 0.1) * dy;
      addGrain(st.p, (c + 0.5 * (r % 2)) * freeGrid.dx + jx, freeLo + (r + 0.5) * dy + jy, d[k],
               Kind::Free);
    }
  } else {
    // Stratified heights, not independent ones: N independent heights leave slabs of a few
    // hundred disks +-8% denser or looser, a gradient across the gap that only drag-limited
    // consolidation (slower than the whole run) could even out. One height per stratum of
    // height/N makes the density uniform across the gap; x stays uniform and independent (a
    // quasi-random x sequence would tilt the arrangement, and a tilted wall grips one way).
    for (int64_t k = 0; k < s.N; ++k)
      addGrain(st.p, rng.uniform(0, st.Lx), freeLo + (k + rng.uniform(0, 1)) * height / s.N, d[k],
               Kind::Free);
  }
  // The top strip turned by 180 degrees, its rough side facing the free disks: the shear
  // cell's own symmetry (x, y) -> (-x, -y) then maps one wall's statistics onto the other's.
  const double mirror = freeLo + height + highest(top);
  for (const auto& g : top) addGrain(st.p, st.Lx - g.x, mirror - g.y, 2 * g.R, Kind::TopWall);
  std::vector<uint8_t> keep(st.p.size(), 1);
  compact(st.p, keep);
  st.nFree = s.N;
}

void finishWalls(State& st, const Scene& s) {
  Particles& p = st.p;
  double yb = 0, yt = 0;
  size_t nb = 0, nt = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == static_cast<uint8_t>(Kind::BottomWall)) yb += p.y[i], ++nb;
    if (p.kind[i] == static_cast<uint8_t>(Kind::TopWall)) yt += p.y[i], ++nt;
  }
  WallState& w = st.walls;
  w.yBottom = yb / nb;
  w.yTop = yt / nt;
  w.surfaceBottom = -INFINITY;
  w.surfaceTop = INFINITY;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == static_cast<uint8_t>(Kind::BottomWall))
      w.surfaceBottom = std::max(w.surfaceBottom, p.y[i] + p.R[i] - w.yBottom);
    if (p.kind[i] == static_cast<uint8_t>(Kind::TopWall))
      w.surfaceTop = std::min(w.surfaceTop, p.y[i] - p.R[i] - w.yTop);
    p.vx[i] = p.vy[i] = p.w[i] = 0;
  }
  w.drag = RoughWalls::topWallDrag(s.wall_drag, nt);
  w.topVx = w.topVy = w.topShift = 0;
}

}  // namespace shearlab
