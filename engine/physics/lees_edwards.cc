#include "engine/physics/lees_edwards.h"

#include "engine/physics/prepare.h"

namespace shearlab {

void LeesEdwards::reindex(const State&) {
  seam_.clear();
  const std::vector<PairState>& pairs = list_->pairs;
  for (size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k].imageY != 0) seam_.push_back(static_cast<int32_t>(k));
}

WallForces LeesEdwards::imposeVelocities(State& s, double gammaDot) {
  const std::vector<PairState>& pairs = list_->pairs;
  const bool friction = !list_->xi.empty();
  // Contact virial sum_pairs r_y f (f = f_N n + f_T t on j from i), from the force pass.
  const double virialX = list_->virialX, virialY = list_->virialY;
  // Force on the images of the seam pairs' partners from their owners: the boundary's work.
  seamX_ = seamY_ = 0;
  for (int32_t k : seam_) {
    const PairState& pk = pairs[k];
    if (pk.fn <= 0) continue;
    const double fT = friction ? -law_->kt * list_->xi[k] : 0.0;
    seamX_ += pk.imageY * (pk.fn * pk.nx - fT * pk.ny);
    seamY_ += pk.imageY * (pk.fn * pk.ny + fT * pk.nx);
  }
  // Booked as the top wall's force, so that sigma = -top_x / L_x = -virial_x / A and
  // p = top_y / L_x = virial_y / A come out of the walls' observables (bottom = -top).
  const double H = s.walls.gap();
  WallForces f;
  f.topX = virialX / H, f.topY = virialY / H;
  f.bottomX = -f.topX, f.bottomY = -f.topY;
  s.walls.topVx = gammaDot * H;
  s.walls.topVy = (f.topY - pressure_ * s.Lx) / s.walls.drag;
  return f;
}

double LeesEdwards::externalPower(const State& s, const WallForces&) const {
  // The image row pushes the grains with -F_seam while moving at (U, dH/dt).
  return -(s.walls.topVx * seamX_ + s.walls.topVy * seamY_);
}

void LeesEdwards::advance(State& s, double dt) {
  s.walls.yTop += s.walls.topVy * dt;
  s.walls.topShift += s.walls.topVx * dt;
}

double leesEdwardsBoxDrag(const Scene& s, const State& st) {
  return kPressure * st.Lx / (st.walls.gap() * s.gammaDot() * s.barostat_rate);
}

void placeLeesEdwards(State& st, const Scene& s, Rng& rng) {
  st.Lx = boxWidth(s);
  const double area = expectedDiskArea(s);
  const double H = static_cast<double>(s.N) * area / (directStartPhi(s) * st.Lx);
  const auto d = drawDiameters(s, static_cast<size_t>(s.N), rng);
  st.p = Particles{};
  st.p.resize(static_cast<size_t>(s.N));
  // Stratified heights, as the walls' direct start: uniform density across the box.
  for (int64_t k = 0; k < s.N; ++k) {
    st.p.x[k] = rng.uniform(0, st.Lx);
    st.p.y[k] = (k + rng.uniform(0, 1)) * H / s.N;
    st.p.R[k] = 0.5 * d[k];
    st.p.kind[k] = static_cast<uint8_t>(Kind::Free);
    st.p.id[k] = static_cast<int32_t>(k);
  }
  st.nFree = s.N;
  st.walls = WallState{};
  st.walls.yBottom = 0;
  st.walls.yTop = H;
  st.walls.surfaceBottom = st.walls.surfaceTop = 0;
  st.walls.drag = 1;  // set for the shear by leesEdwardsBoxDrag
}

}  // namespace shearlab
