#include "golden_scene.h"

#include <cmath>
#include <cstdint>

#include "render_fixture.h"

namespace shearlab::testing {
namespace {

// splitmix64: the same numbers everywhere (std:: distributions are not portable).
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double between(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  uint64_t state_;
};

void addGrain(Snapshot& s, double x, double y, double R, uint8_t kind) {
  s.x.push_back(x), s.y.push_back(y), s.R.push_back(R), s.kind.push_back(kind);
}

}  // namespace

Snapshot goldenSnapshot(bool sheared) {
  Rng rng(20240613);
  Snapshot s;
  s.scene = "golden";
  s.phase = sheared ? Phase::Shear : Phase::Sediment;
  s.gammaDot = sheared ? 0.01 : 0.0;
  s.strain = sheared ? 3.25 : 0.0;
  s.time = s.strain / 0.01;
  s.mu_p = 0.5;
  const double a = 1.02, rowH = a * std::sqrt(3.0) / 2;
  const int perRow = 14, rows = 10;
  s.Lx = perRow * a;
  s.yBottom = 0.5;
  for (int k = 0; k < perRow; ++k) addGrain(s, (k + 0.5) * a, 0.5, 0.5, 1);
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < perRow; ++k) {
      const double x = std::fmod((k + 0.5 * (r % 2)) * a + rng.between(-0.08, 0.08) + s.Lx, s.Lx);
      addGrain(s, x, 1.45 + r * rowH + rng.between(-0.06, 0.06), rng.between(0.42, 0.53), 0);
    }
  s.yTop = 1.45 + (rows - 1) * rowH + 0.98;  // touching the top row
  for (int k = 0; k < perRow; ++k) addGrain(s, k * a + 0.25, s.yTop, 0.5, 2);
  for (size_t i = 0; i < s.size(); ++i) {
    const double affine = s.gammaDot * (s.y[i] - s.yBottom);
    const double scale = sheared ? s.gammaDot : 0.004;
    const bool wall = s.kind[i] != 0;
    s.vx.push_back(wall ? affine : affine + scale * rng.between(-2.0, 2.0));
    s.vy.push_back(wall ? 0.0 : scale * rng.between(-1.5, 1.5));
    s.w.push_back(wall ? 0.0 : -s.gammaDot / 2 + scale * rng.between(-1.0, 1.0));
    s.theta.push_back(rng.between(0, 6.283185307179586));
  }
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      dx -= s.Lx * std::round(dx / s.Lx);
      const double dy = s.y[j] - s.y[i], d = std::hypot(dx, dy);
      if (d > s.R[i] + s.R[j] + 0.09 || (s.kind[i] != 0 && s.kind[i] == s.kind[j])) continue;
      const double fn = 0.05 + rng.between(0, 1) * rng.between(0, 2);
      const bool sliding = rng.uniform() < 0.3;
      s.contacts.push_back(
          {int32_t(i), int32_t(j), fn, sliding ? 0.5 * fn : 0.2 * fn, dx / d, dy / d, sliding});
    }
  if (sheared) {
    Sample m;
    m.strain = s.strain, m.mu = 0.42, m.phi = 0.812, m.J = 0.01, m.chi = 0.31;
    s.latest = m;
  }
  return s;
}

std::vector<GoldenCase> goldenCases() {
  return {
      {"golden_contacts.png", "contacts"},
      {"golden_nonaffine.png", "nonaffine", true},
      {"golden_rotation.png", "rotation"},
      {"golden_clusters.png", "clusters"},
      {"golden_rigidity.png", "rigidity"},
      {"golden_plain.png", "plain"},
      {"golden_nonaffine_preparation.png", "nonaffine", false, false},
      // Without DejaVu Sans: ImGui's built-in font and the ASCII names.
      {"golden_ascii_rotation.png", "rotation", false, true, true},
      {"golden_ascii_nonaffine_preparation.png", "nonaffine", false, false, true},
  };
}

RgbaImage renderGolden(const GoldenCase& c) {
  OffscreenRenderer renderer(kGoldenWidth, kGoldenHeight,
                             c.ascii ? kMissingFont : shearlabFontPath());
  RenderOptions options;
  options.mode.arrows = c.arrows;
  return renderer.render(goldenSnapshot(c.sheared), c.mode, options);
}

}  // namespace shearlab::testing
