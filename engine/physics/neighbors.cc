#include "engine/physics/neighbors.h"

#include <algorithm>
#include <cmath>

namespace shearlab {

bool NeighborList::stale(double maxDisp2, double gammaDot, double time) const {
  if (start.empty()) return true;
  // A pair outside the list was farther than r_c + skin; to touch now its relative
  // displacement must exceed skin: twice the largest non-affine displacement plus the affine
  // shear between two centres less than r_c + 2 d apart in y.
  const double d = std::sqrt(maxDisp2);
  const double affine = std::abs(gammaDot) * (maxContactDistance + 2 * d) * (time - time0);
  return 2 * d + affine >= skin;
}

void NeighborList::rebuild(State& s, double skinWidth, bool friction) {
  Particles& p = s.p;
  const size_t n = p.size();
  const double Lx = s.Lx;
  skin = skinWidth;

  double rMax = 0, yMin = INFINITY, yMax = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    p.x[i] -= Lx * std::floor(p.x[i] / Lx);
    if (p.x[i] >= Lx) p.x[i] -= Lx;  // floor round-off at the upper edge
    rMax = std::max(rMax, p.R[i]);
    yMin = std::min(yMin, p.y[i]);
    yMax = std::max(yMax, p.y[i]);
  }
  maxContactDistance = 2 * rMax;
  const double cut = maxContactDistance + skin;
  const int nxC = std::max(1, static_cast<int>(Lx / cut));
  const double cellW = Lx / nxC;
  const int nyC = std::max(1, static_cast<int>((yMax - yMin) / cut) + 1);
  const int cells = nxC * nyC;

  // Stable counting sort into row-major cell order.
  cellOf_.resize(n);
  cellStart_.assign(cells + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const int cx = std::min(nxC - 1, static_cast<int>(p.x[i] / cellW));
    const int cy = std::min(nyC - 1, static_cast<int>((p.y[i] - yMin) / cut));
    cellOf_[i] = cy * nxC + cx;
    ++cellStart_[cellOf_[i] + 1];
  }
  for (int c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  order_.resize(n);
  newOf_.resize(n);
  {
    std::vector<int32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (size_t i = 0; i < n; ++i) {
      const int32_t k = fill[cellOf_[i]]++;
      order_[k] = static_cast<int32_t>(i);
      newOf_[i] = k;
    }
  }
  const std::vector<int32_t> oldStart = start;
  carryOver(oldStart, friction);
  p.permute(order_);
  rowStart.resize(nyC + 1);
  for (int r = 0; r <= nyC; ++r) rowStart[r] = cellStart_[r * nxC];

  // Pairs: same row (j > i) and the row above, in the neighbouring columns.
  start.assign(n + 1, 0);
  split.assign(n, 0);
  pairs.clear();
  const double halfL = 0.5 * Lx;
  for (int cy = 0; cy < nyC; ++cy) {
    for (int cx = 0; cx < nxC; ++cx) {
      int cols[3] = {(cx + nxC - 1) % nxC, cx, (cx + 1) % nxC};
      const int ncols = nxC >= 3 ? 3 : nxC;
      if (nxC < 3) cols[0] = 0, cols[1] = 1;
      const int c = cy * nxC + cx;
      for (int32_t i = cellStart_[c]; i < cellStart_[c + 1]; ++i) {
        start[i] = static_cast<int32_t>(pairs.size());
        split[i] = -1;
        const bool iFree = p.isFree(i);
        for (int row = cy; row <= std::min(cy + 1, nyC - 1); ++row) {
          if (row == cy + 1) split[i] = static_cast<int32_t>(pairs.size());
          for (int q = 0; q < ncols; ++q) {
            const int cj = row * nxC + cols[q];
            for (int32_t j = cellStart_[cj]; j < cellStart_[cj + 1]; ++j) {
              if (j <= i || (!iFree && !p.isFree(j))) continue;
              double dx = p.x[j] - p.x[i];
              int8_t img = 0;
              if (dx > halfL)
                img = -1;
              else if (dx < -halfL)
                img = 1;
              dx += img * Lx;
              const double dy = p.y[j] - p.y[i];
              const double rc = p.R[i] + p.R[j] + skin;
              if (dx * dx + dy * dy >= rc * rc) continue;
              pairs.push_back(PairState{j, img, 0, 0, 0.0, 0.0, 0.0});
            }
          }
        }
      }
    }
  }
  start[n] = static_cast<int32_t>(pairs.size());
  for (size_t i = 0; i < n; ++i)
    if (split[i] < 0) split[i] = start[i + 1];  // top row: no row above
  carryX.assign(n, 0.0);
  carryY.assign(n, 0.0);
  carryT.assign(n, 0.0);

  xi.assign(friction ? pairs.size() : 0, 0.0);
  for (size_t i = 0; i < n; ++i) {
    for (int32_t c = carriedStart_[i]; c < carriedStart_[i + 1]; ++c) {
      const Carried& h = carried_[c];
      for (int32_t k = start[i]; k < start[i + 1]; ++k) {
        PairState& pk = pairs[k];
        if (pk.partner != h.partner) continue;
        pk.fn = h.fn;
        pk.nx = h.nx;
        pk.ny = h.ny;
        if (friction) {
          xi[k] = h.xi;
          pk.sliding = h.sliding;
        }
        break;
      }
    }
  }

  x0 = p.x;
  y0 = p.y;
  time0 = s.time;
  ++builds;
}

void NeighborList::carryOver(const std::vector<int32_t>& oldStart, bool friction) {
  const size_t n = newOf_.size();
  carriedStart_.assign(n + 1, 0);
  carried_.clear();
  if (oldStart.size() != n + 1) return;  // first build, or the particle set changed
  const bool hadFriction = !xi.empty();
  // Count, then fill buckets keyed by the lower new index (the new owner).
  for (size_t i = 0; i < n; ++i)
    for (int32_t k = oldStart[i]; k < oldStart[i + 1]; ++k)
      if (pairs[k].fn > 0) {
        const int32_t a = newOf_[i], b = newOf_[pairs[k].partner];
        ++carriedStart_[std::min(a, b) + 1];
      }
  for (size_t i = 0; i < n; ++i) carriedStart_[i + 1] += carriedStart_[i];
  carried_.resize(carriedStart_[n]);
  std::vector<int32_t> fill(carriedStart_.begin(), carriedStart_.end() - 1);
  for (size_t i = 0; i < n; ++i)
    for (int32_t k = oldStart[i]; k < oldStart[i + 1]; ++k) {
      const PairState& pk = pairs[k];
      if (pk.fn <= 0) continue;
      const int32_t a = newOf_[i], b = newOf_[pk.partner];
      const bool flipped = b < a;  // the new owner is the old partner: the normal turns round
      Carried h;
      h.partner = flipped ? a : b;
      h.fn = pk.fn;
      h.nx = flipped ? -pk.nx : pk.nx;
      h.ny = flipped ? -pk.ny : pk.ny;
      h.xi = hadFriction && friction ? xi[k] : 0.0;  // xi is symmetric in i <-> j
      h.sliding = hadFriction && friction ? pk.sliding : 0;
      carried_[fill[std::min(a, b)]++] = h;
    }
}

std::vector<std::pair<int32_t, int32_t>> bruteForcePairs(const State& s, double skin) {
  std::vector<std::pair<int32_t, int32_t>> out;
  const Particles& p = s.p;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      if (!p.isFree(i) && !p.isFree(j)) continue;
      double dx = p.x[j] - p.x[i];
      dx -= s.Lx * std::round(dx / s.Lx);
      const double dy = p.y[j] - p.y[i];
      const double rc = p.R[i] + p.R[j] + skin;
      if (dx * dx + dy * dy < rc * rc)
        out.emplace_back(static_cast<int32_t>(i), static_cast<int32_t>(j));
    }
  return out;
}

}  // namespace shearlab
