#include "engine/physics/stiffest_mode.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/drag.h"
#include "engine/physics/inertia.h"
#include "engine/physics/rng.h"

namespace shearlab {

namespace {
// A contact's normal stiffness in the linearised step: k_n, plus its dashpot's 2 c_n / dt.
double normalStiffness(const Particles& p, size_t i, size_t j, double kn,
                       const NormalDashpots& dashpots) {
  if (!(dashpots.zeta > 0) || !p.isFree(i) || !p.isFree(j)) return kn;
  const double mi = diskMass(dashpots.density, p.R[i]), mj = diskMass(dashpots.density, p.R[j]);
  return kn + 2 * normalDamping(dashpots.zeta, kn, reducedMass(mi, mj)) / dashpots.dt;
}

// The largest diagonal entry of D^-1/2 K D^-1/2: k_n b_n^2 + k_t b_t^2 per degree of freedom.
double largestDiagonal(const State& s, const NeighborList& nl, const ContactLaw& law,
                       const ModeWeights& weights, bool friction, const NormalDashpots& dashpots,
                       std::vector<double>& diagonal) {
  const Particles& p = s.p;
  const size_t n = p.size(), wall = 3 * n;
  const auto topWall = static_cast<uint8_t>(Kind::TopWall);
  const std::vector<double>&wt = weights.translation, &wr = weights.rotation;
  const double ww = weights.wall;
  diagonal.assign(3 * n + 1, 0.0);
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (!(pk.fn > 0)) continue;
      const size_t j = static_cast<size_t>(pk.partner);
      const double yi = p.kind[i] == topWall ? ww : wt[i], yj = p.kind[j] == topWall ? ww : wt[j];
      const double kt = friction && !pk.sliding ? law.kt : 0.0;
      const double kn = normalStiffness(p, i, j, law.kn, dashpots);
      const double nx2 = pk.nx * pk.nx, ny2 = pk.ny * pk.ny;
      const size_t iy = p.kind[i] == topWall ? wall : 3 * i + 1;
      const size_t jy = p.kind[j] == topWall ? wall : 3 * j + 1;
      diagonal[3 * i] += wt[i] * wt[i] * (kn * nx2 + kt * ny2);
      diagonal[3 * j] += wt[j] * wt[j] * (kn * nx2 + kt * ny2);
      diagonal[iy] += yi * yi * (kn * ny2 + kt * nx2);
      diagonal[jy] += yj * yj * (kn * ny2 + kt * nx2);
      diagonal[3 * i + 2] += kt * p.R[i] * p.R[i] * wr[i] * wr[i];
      diagonal[3 * j + 2] += kt * p.R[j] * p.R[j] * wr[j] * wr[j];
    }
  return *std::max_element(diagonal.begin(), diagonal.end());
}
}  // namespace

ModeWeights dragWeights(const State& s, bool rotation, double wallDrag, double rho, double dt) {
  ModeWeights w;
  fillDragWeights(s, rotation, wallDrag, rho, dt, w);
  return w;
}

void fillDragWeights(const State& s, bool rotation, double wallDrag, double rho, double dt,
                     ModeWeights& w) {
  const Particles& p = s.p;
  w.translation.assign(p.size(), 0.0);
  w.rotation.assign(p.size(), 0.0);
  for (size_t i = 0; i < p.size(); ++i)
    if (p.isFree(i)) {
      w.translation[i] = 1 / std::sqrt(translationalDrag() + 2 * diskMass(rho, p.R[i]) / dt);
      if (rotation)
        w.rotation[i] =
            1 / std::sqrt(rotationalDrag(p.R[i]) + 2 * diskMomentOfInertia(rho, p.R[i]) / dt);
    }
  w.wall = wallDrag > 0 ? 1 / std::sqrt(wallDrag) : 0.0;
}

void iterateStiffestMode(const State& s, const NeighborList& nl, const ContactLaw& law,
                         const ModeWeights& weights, int warmIterations, int coldIterations,
                         StiffestMode& mode, const NormalDashpots& dashpots) {
  const Particles& p = s.p;
  const bool friction = law.friction() && nl.xi.size() == nl.pairs.size();
  const size_t n = p.size(), wall = 3 * n;
  const auto topWall = static_cast<uint8_t>(Kind::TopWall);
  const std::vector<double>&wt = weights.translation, &wr = weights.rotation;
  const double ww = weights.wall;

  // Work in grain order; the mode is kept by id.
  std::vector<double>&v = mode.work, &g = mode.gradient;
  v.assign(3 * n + 1, 0.0);
  g.assign(3 * n + 1, 0.0);
  double warm = 0;
  if (mode.vector.size() == v.size() && mode.friction == friction) {
    for (size_t i = 0; i < n; ++i)
      for (size_t c = 0; c < 3; ++c) v[3 * i + c] = mode.vector[3 * p.id[i] + c];
    v[wall] = mode.vector[wall];
    // A warm start from an earlier state may carry weight on degrees of freedom held now.
    for (size_t i = 0; i < n; ++i) {
      if (!(wt[i] > 0)) v[3 * i] = v[3 * i + 1] = 0;
      if (!(wr[i] > 0)) v[3 * i + 2] = 0;
    }
    if (!(ww > 0)) v[wall] = 0;
    for (double x : v) warm += x * x;
  }
  int iterations = warmIterations;
  if (!(warm > 0) || !std::isfinite(warm)) {  // none, or one of a state without contacts
    iterations = coldIterations;
    std::fill(v.begin(), v.end(), 0.0);
    Rng rng(0x5eed5eedULL);  // fixed start: the estimate is reproducible
    for (size_t i = 0; i < n; ++i) {
      if (wt[i] > 0) v[3 * i] = rng.uniform(-1, 1), v[3 * i + 1] = rng.uniform(-1, 1);
      if (wr[i] > 0) v[3 * i + 2] = rng.uniform(-1, 1);
    }
    if (ww > 0) v[wall] = rng.uniform(-1, 1);
  }

  mode.lambda = 0;
  mode.wallShare = 0;
  mode.friction = friction;
  mode.diagonal = largestDiagonal(s, nl, law, weights, friction, dashpots, mode.diagonals);
  for (int it = 0; it < iterations; ++it) {
    double norm = 0;
    for (double x : v) norm += x * x;
    if (!(norm > 0) || !std::isfinite(norm)) break;  // nothing can move
    norm = std::sqrt(norm);
    for (double& x : v) x /= norm;
    std::fill(g.begin(), g.end(), 0.0);
    auto dy = [&](size_t a) { return p.kind[a] == topWall ? ww * v[wall] : wt[a] * v[3 * a + 1]; };
    auto addFy = [&](size_t a, double f) {
      if (p.kind[a] == topWall)
        g[wall] += f * ww;
      else
        g[3 * a + 1] += f * wt[a];
    };
    for (size_t i = 0; i + 1 < nl.start.size(); ++i)
      for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        const PairState& pk = nl.pairs[k];
        if (!(pk.fn > 0)) continue;
        const size_t j = static_cast<size_t>(pk.partner);
        const double ddx = wt[j] * v[3 * j] - wt[i] * v[3 * i], ddy = dy(j) - dy(i);
        const double dn = ddx * pk.nx + ddy * pk.ny;
        const double kn = normalStiffness(p, i, j, law.kn, dashpots);
        double fx = kn * dn * pk.nx, fy = kn * dn * pk.ny;
        if (friction && !pk.sliding) {
          const double ds = -ddx * pk.ny + ddy * pk.nx -
                            (p.R[j] * wr[j] * v[3 * j + 2] + p.R[i] * wr[i] * v[3 * i + 2]);
          const double ft = law.kt * ds;
          fx -= ft * pk.ny;
          fy += ft * pk.nx;
          g[3 * j + 2] -= p.R[j] * ft * wr[j];
          g[3 * i + 2] -= p.R[i] * ft * wr[i];
        }
        g[3 * j] += fx * wt[j];
        g[3 * i] -= fx * wt[i];
        addFy(j, fy);
        addFy(i, -fy);
      }
    double rayleigh = 0;
    for (size_t k = 0; k < v.size(); ++k) rayleigh += v[k] * g[k];
    mode.lambda = rayleigh;
    mode.wallShare = v[wall] * v[wall];
    v.swap(g);
  }
  mode.vector.assign(v.size(), 0.0);
  for (size_t i = 0; i < n; ++i)
    for (size_t c = 0; c < 3; ++c) mode.vector[3 * p.id[i] + c] = v[3 * i + c];
  mode.vector[wall] = v[wall];
}

}  // namespace shearlab
