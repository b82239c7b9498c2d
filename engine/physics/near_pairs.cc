#include "engine/physics/near_pairs.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/neighbors.h"

namespace shearlab {
namespace {

// The list is kept while the bound stays below this share of the margin: room for the
// rounding of positions (~1e-13 at x ~ 1,000) against a margin of 1e-4 skin or more.
constexpr double kHeldShare = 0.999;
// How many steps a list should hold, and the margins allowed, as shares of the skin.
constexpr int64_t kShortestHold = 6, kLongestHold = 24;
constexpr double kFirstMargin = 0.02, kWidestMargin = 0.25, kNarrowestMargin = 1e-4;

int32_t pairTotal(const NearPairsFrame& f) {
  return f.start[f.rowStart[f.rows]];
}

// The box around the disks' non-affine displacements u, and their sum: NaN or inf if any u is
// (min and max would pass a NaN over).
struct Spread {
  double loX = INFINITY, hiX = -INFINITY, loY = INFINITY, hiY = -INFINITY, probe = 0;
};

// In four interleaved lanes, so that the minima and maxima do not wait on one another: min
// and max give the same box in any order, and the probe only has to be finite or not.
void widen(Spread& box, const double* x, const double* y, const double* x0, const double* y0,
           int32_t count, double dS) {
  constexpr int kLanes = 4;
  double loX[kLanes], hiX[kLanes], loY[kLanes], hiY[kLanes], probe[kLanes];
  for (int q = 0; q < kLanes; ++q)
    loX[q] = box.loX, hiX[q] = box.hiX, loY[q] = box.loY, hiY[q] = box.hiY, probe[q] = 0;
  const auto take = [&](int q, int32_t k) {
    const double ux = x[k] - x0[k] - dS * y0[k];
    const double uy = y[k] - y0[k];
    loX[q] = std::min(loX[q], ux), hiX[q] = std::max(hiX[q], ux);
    loY[q] = std::min(loY[q], uy), hiY[q] = std::max(hiY[q], uy);
    probe[q] += ux + uy;
  };
  int32_t k = 0;
  for (; k + kLanes <= count; k += kLanes)
    for (int q = 0; q < kLanes; ++q) take(q, k + q);
  for (; k < count; ++k) take(0, k);
  for (int q = 0; q < kLanes; ++q) {
    box.loX = std::min(box.loX, loX[q]), box.hiX = std::max(box.hiX, hiX[q]);
    box.loY = std::min(box.loY, loY[q]), box.hiY = std::max(box.hiY, hiY[q]);
    box.probe += probe[q];
  }
}
}  // namespace

void NearPairs::update(const NearPairsFrame& f, int firstRow, int lastRow, int64_t listBuild,
                       double skin) {
  ++updates;
  const bool sameList = firstRow == firstRow_ && lastRow == lastRow_ && listBuild == listBuild_ &&
                        pairCount_ == static_cast<size_t>(pairTotal(f)) && f.Lx == Lx_ &&
                        f.pass == lastPass_ + 1;
  lastPass_ = f.pass;
  // Not "bound >= held": a NaN bound lists again.
  if (sameList && skin == skin_ && separationChangeBound(f) < kHeldShare * margin_) return;
  // The margin carries over a new neighbour list; only motion that outran it adjusts it.
  const int64_t held = updates - 1 - listedAt_;
  if (skin != skin_)
    margin_ = kFirstMargin * skin;
  else if (sameList && held < kShortestHold)
    margin_ = std::min(2 * margin_, kWidestMargin * skin);
  else if (sameList && held > kLongestHold)
    margin_ = std::max(0.5 * margin_, kNarrowestMargin * skin);
  listBuild_ = listBuild, skin_ = skin, Lx_ = f.Lx;
  pairCount_ = static_cast<size_t>(pairTotal(f));
  listedAt_ = updates;
  list(f, firstRow, lastRow);
}

// A disk's displacement since the listing is split as d_i = u_i + dS (y_i0, 0), the affine
// part of the strain dS since then. A pair's separation (with its images) then changes by
//   u_j - u_i + dS (s_y0, 0) + m (d shift - dS H_0, dH)      (m = imageY),
// where its separation in y when listed, s_y0 = s_y - (u_jy - u_iy) - m dH, is at most
// 2 R_max + spread_y + |dH| in size for a pair touching now. |u_j - u_i| is at most the
// diagonal of the box around all u.
double NearPairs::separationChangeBound(const NearPairsFrame& f) const {
  if (x_.empty()) return 0;  // no disks, no pairs
  const double dS = f.strain - strain_;
  Spread box;
  const int32_t watched = watchEnd_ - watchBegin_;
  widen(box, f.x + watchBegin_, f.y + watchBegin_, x_.data(), y_.data(), watched, dS);
  widen(box, f.x + seamBegin_, f.y + seamBegin_, x_.data() + watched, y_.data() + watched,
        seamEnd_ - seamBegin_, dS);
  if (!std::isfinite(box.probe)) return NAN;
  const double spreadX = box.hiX - box.loX, spreadY = box.hiY - box.loY;
  const double dH = f.H - H_;
  const double image = f.periodicY ? std::hypot(f.shift - shift_ - dS * H_, dH) : 0.0;
  return std::hypot(spreadX, spreadY) +
         std::abs(dS) * (f.maxContactDistance + spreadY + std::abs(dH)) + image;
}

void NearPairs::list(const NearPairsFrame& f, int firstRow, int lastRow) {
  firstRow_ = firstRow, lastRow_ = lastRow;
  // Owners in rows [firstRow, lastRow), partners up to the row above; a Lees-Edwards top
  // row's partners also in row 0 through the seam (already watched when firstRow is 0).
  watchBegin_ = f.rowStart[firstRow];
  watchEnd_ = f.rowStart[std::min(lastRow + 1, f.rows)];
  seamBegin_ = seamEnd_ = 0;
  if (f.periodicY && lastRow == f.rows && firstRow > 0) seamEnd_ = f.rowStart[1];
  x_.clear(), y_.clear();
  for (const auto& [begin, end] : {std::pair{watchBegin_, watchEnd_}, {seamBegin_, seamEnd_}}) {
    x_.insert(x_.end(), f.x + begin, f.x + end);
    y_.insert(y_.end(), f.y + begin, f.y + end);
  }
  strain_ = f.strain, shift_ = f.shift, H_ = f.H;

  const int32_t first = f.start[f.rowStart[firstRow]], last = f.start[f.rowStart[lastRow]];
  pairs.resize(last - first);
  rowBegin.resize(lastRow - firstRow + 1);
  int32_t n = 0;
  for (int r = firstRow; r < lastRow; ++r) {
    rowBegin[r - firstRow] = n;
    for (int32_t k = f.start[f.rowStart[r]]; k < f.start[f.rowStart[r + 1]]; ++k) {
      const PairState& pk = f.pairs[k];
      const int32_t i = f.owner[k], j = pk.partner;
      const double dx = f.x[j] - f.x[i] + pk.image * f.Lx + pk.imageY * f.shift;
      const double dy = f.y[j] - f.y[i] + pk.imageY * f.H;
      const double reach = f.R[i] + f.R[j] + margin_;
      pairs[n] = k;
      // Not ">=": a NaN distance is listed, as the contact law would take it.
      n += static_cast<int32_t>(!(dx * dx + dy * dy >= reach * reach) | (pk.fn > 0));
    }
  }
  rowBegin[lastRow - firstRow] = n;
  pairs.resize(n);
  ++listings;
}

}  // namespace shearlab
