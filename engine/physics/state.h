// Particle data as structure-of-arrays, kept in spatial (cell) order by the neighbour list so
// that pair loops stream through memory. `id` maps back to the stable particle number.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace shearlab {

enum class Kind : uint8_t { Free = 0, BottomWall = 1, TopWall = 2 };

struct Particles {
  std::vector<double> x, y;    // centre (x unwrapped between neighbour rebuilds)
  std::vector<double> R;       // radius
  std::vector<double> vx, vy;  // velocity of the last step
  std::vector<double> w;       // angular velocity, counter-clockwise positive
  std::vector<double> theta;   // accumulated rotation angle (for drawing)
  std::vector<double> fx, fy;  // total contact (+ external) force of the last step
  std::vector<double> tq;      // total contact torque of the last step
  std::vector<uint8_t> kind;   // Kind
  std::vector<int32_t> id;     // stable identity 0..n-1

  size_t size() const { return x.size(); }
  void resize(size_t n);
  // Reorder so that new index k holds what old index order[k] held.
  void permute(const std::vector<int32_t>& order);
  bool isFree(size_t i) const { return kind[i] == static_cast<uint8_t>(Kind::Free); }
  size_t countKind(Kind k) const;
  // Lowest and highest centre height of the grains of kind k; nothing when there are none.
  std::optional<std::pair<double, double>> heightRange(Kind k) const;
};

// Rigid rough walls: the bottom one at rest, the top one driven along x at U = gamma_dot H and
// free along y under the imposed pressure.
struct WallState {
  double yBottom = 0;        // mean centre height of bottom wall grains (y_b)
  double yTop = 0;           // mean centre height of top wall grains (y_t)
  double topVx = 0;          // U of the last step
  double topVy = 0;          // dy_t/dt of the last step
  double topShift = 0;       // total x displacement of the top wall
  double drag = 1;           // eta_w
  double surfaceBottom = 0;  // highest point of bottom wall grains, relative to yBottom
  double surfaceTop = 0;     // lowest point of top wall grains, relative to yTop
  double gap() const { return yTop - yBottom; }
};

struct State {
  Particles p;
  double Lx = 0;
  double time = 0;    // time since shear started
  int64_t step = 0;   // steps since shear started
  double strain = 0;  // shear strain: sum of gamma_dot dt over the shear steps
  WallState walls;
  int64_t nFree = 0;
};

}  // namespace shearlab
