#include "engine/physics/neighbors.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/array_slack.h"
#include "engine/physics/lees_edwards_images.h"

namespace shearlab {

void NeighborList::setOwners() {
  reserveWithSlack(owner, pairs.size());
  owner.resize(pairs.size());
  for (size_t i = 0; i + 1 < start.size(); ++i)
    std::fill(owner.begin() + start[i], owner.begin() + start[i + 1], static_cast<int32_t>(i));
}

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
  if (periodicY) wrapLeesEdwards(s);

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
  // Walls: rows of height `cut` from the lowest centre. Lees-Edwards: rows tile [0, H) exactly
  // (the top row meets row 0 through the seam); fewer than 3 rows make one row searched whole.
  int nyC = std::max(1, static_cast<int>((yMax - yMin) / cut) + 1);
  double rowH = cut;
  if (periodicY) {
    yMin = 0;
    nyC = static_cast<int>(s.walls.gap() / cut);
    if (nyC < 3) nyC = 1;
    rowH = s.walls.gap() / nyC;
  }
  const int cells = nxC * nyC;

  // Stable counting sort into row-major cell order.
  cellOf_.resize(n);
  cellStart_.assign(cells + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const int cx = std::min(nxC - 1, static_cast<int>(p.x[i] / cellW));
    const int cy = std::min(nyC - 1, static_cast<int>((p.y[i] - yMin) / rowH));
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
  reserveWithSlack(start, n + 1);
  reserveWithSlack(split, n);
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
        if (periodicY && nyC == 1) {  // tiny box: every partner, through whichever image
          oneRowPairs(s, i);
          continue;
        }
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
              pairs.push_back(PairState{j, img, 0, 0, 0, 0.0, 0.0, 0.0});
            }
          }
        }
        if (periodicY && cy == nyC - 1) {  // the top row's row above: row 0's sheared image
          split[i] = static_cast<int32_t>(pairs.size());
          seamPairs(s, i, nxC, cellW, cut);
        }
      }
    }
  }
  start[n] = static_cast<int32_t>(pairs.size());
  for (size_t i = 0; i < n; ++i)
    if (split[i] < 0) split[i] = start[i + 1];  // top row: no row above
  setOwners();
  for (auto* a : {&carryX, &carryY, &carryT, &x0, &y0}) reserveWithSlack(*a, n);
  carryX.assign(n, 0.0);
  carryY.assign(n, 0.0);
  carryT.assign(n, 0.0);

  if (friction) reserveWithSlack(xi, pairs.size());
  xi.assign(friction ? pairs.size() : 0, 0.0);
  restoreCarried(friction);

  x0 = p.x;
  y0 = p.y;
  time0 = s.time;
  ++builds;
}

void NeighborList::seamPairs(const State& s, int32_t i, int nxC, double cellW, double cut) {
  const Particles& p = s.p;
  const double Lx = s.Lx, H = s.walls.gap(), offset = s.walls.topShift;
  // Row 0's image covers x_j + offset: the columns of x_i - offset -+ cut, each once.
  const double xs = p.x[i] - offset;
  const int c0 = static_cast<int>(std::floor((xs - cut) / cellW));
  const int c1 = static_cast<int>(std::floor((xs + cut) / cellW));
  const int count = std::min(nxC, c1 - c0 + 1);
  for (int q = 0; q < count; ++q) {
    const int cx = ((c0 + q) % nxC + nxC) % nxC;
    for (int32_t j = cellStart_[cx]; j < cellStart_[cx + 1]; ++j) {
      const double sx = p.x[j] + offset - p.x[i];
      const int img = static_cast<int>(-std::round(sx / Lx));
      const double dx = sx + img * Lx, dy = p.y[j] + H - p.y[i];
      const double rc = p.R[i] + p.R[j] + skin;
      if (dx * dx + dy * dy >= rc * rc) continue;
      pairs.push_back(PairState{j, static_cast<int8_t>(img), 0, 1, 0, 0.0, 0.0, 0.0});
    }
  }
}

void NeighborList::oneRowPairs(const State& s, int32_t i) {
  const Particles& p = s.p;
  for (int32_t j = i + 1; j < static_cast<int32_t>(p.size()); ++j) {
    const ShearedImage m = nearestShearedImage(p.x[j] - p.x[i], p.y[j] - p.y[i], s.Lx,
                                               s.walls.gap(), s.walls.topShift);
    const double rc = p.R[i] + p.R[j] + skin;
    if (m.dx * m.dx + m.dy * m.dy >= rc * rc) continue;
    pairs.push_back(PairState{j, static_cast<int8_t>(m.imageX), 0, static_cast<int8_t>(m.imageY), 0,
                              0.0, 0.0, 0.0});
  }
}

// Carried contacts are bucketed by the lower new index and oriented from it to the higher one;
// a pair may now be owned by either end (a Lees-Edwards seam pair is owned by its top-row end).
void NeighborList::restoreCarried(bool friction) {
  const size_t n = start.size() - 1;
  if (carried_.empty()) return;
  for (size_t i = 0; i < n; ++i)
    for (int32_t k = start[i]; k < start[i + 1]; ++k) {
      PairState& pk = pairs[k];
      const int32_t a = std::min<int32_t>(static_cast<int32_t>(i), pk.partner);
      const int32_t b = std::max<int32_t>(static_cast<int32_t>(i), pk.partner);
      for (int32_t c = carriedStart_[a]; c < carriedStart_[a + 1]; ++c) {
        const Carried& h = carried_[c];
        if (h.partner != b) continue;
        const double sign = a == static_cast<int32_t>(i) ? 1.0 : -1.0;
        pk.fn = h.fn;
        pk.nx = sign * h.nx;
        pk.ny = sign * h.ny;
        if (friction) {
          xi[k] = h.xi;
          pk.sliding = h.sliding;
        }
        break;
      }
    }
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

std::vector<std::pair<int32_t, int32_t>> bruteForcePairs(const State& s, double skin,
                                                         bool periodicY) {
  std::vector<std::pair<int32_t, int32_t>> out;
  const Particles& p = s.p;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      if (!p.isFree(i) && !p.isFree(j)) continue;
      double dx = p.x[j] - p.x[i];
      double dy = p.y[j] - p.y[i];
      if (periodicY) {
        const ShearedImage m = nearestShearedImage(dx, dy, s.Lx, s.walls.gap(), s.walls.topShift);
        dx = m.dx, dy = m.dy;
      } else {
        dx -= s.Lx * std::round(dx / s.Lx);
      }
      const double rc = p.R[i] + p.R[j] + skin;
      if (dx * dx + dy * dy < rc * rc)
        out.emplace_back(static_cast<int32_t>(i), static_cast<int32_t>(j));
    }
  return out;
}

}  // namespace shearlab
