// The pairs of a thread's cell rows that may touch before the rows' disks have moved a
// margin relative to the affine shear: the listed force kernel runs the contact law on these
// only, and lists them again once the disks may have moved that far. A pair left out is
// apart and has f_N = 0, the only history the law reads then (it had none when listed, and
// could not have touched since), so the law would leave it alone: skipping it changes no
// bit. The listing was a pass over every pair on every step, 29% of the listed kernel's
// time. Radii are taken to change only with a new neighbour list.
//
// The margin follows the motion: a wide one keeps the list longer but lists more pairs that
// do not touch, each a mispredicted branch in the kernel. It is doubled when a list held for
// fewer than kShortestHold steps and halved when one held for more than kLongestHold
// (docs/benchmarks.md "Near pairs").
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shearlab {

struct PairState;

// What the list and its check read of the state and the neighbour list.
struct NearPairsFrame {
  const double *x = nullptr, *y = nullptr, *R = nullptr;
  const PairState* pairs = nullptr;
  const int32_t *start = nullptr, *owner = nullptr, *rowStart = nullptr;
  int rows = 0;
  bool periodicY = false;         // Lees-Edwards: the top row's pairs reach row 0 through the seam
  double Lx = 0;                  // x image
  double shift = 0, H = 0;        // Lees-Edwards image one box up (0 with walls)
  double strain = 0;              // what the affine part of a disk's displacement is counted from
  double maxContactDistance = 0;  // 2 R_max: bounds a touching pair's separation in y
  int64_t pass = 0;               // this force pass's number (NeighborList::forcePasses)
};

struct NearPairs {
  // Pair indices of rows [firstRow, lastRow), ascending; row r's from rowBegin[r - firstRow].
  std::vector<int32_t> pairs, rowBegin;
  // Benchmarks read these: how often the list was made, and checked.
  int64_t listings = 0, updates = 0;

  // Keeps the list if no pair it left out can touch now, else lists the rows' pairs again.
  // listBuild identifies the neighbour list (its pair indices change at every rebuild). A
  // list is kept only through consecutive passes: one it did not see (by the per-disk
  // kernel, or another thread's rows) may have left a contact it does not hold. The margin
  // stays within [1e-4, 0.25] skin.
  void update(const NearPairsFrame& f, int firstRow, int lastRow, int64_t listBuild, double skin);
  double margin() const { return margin_; }
  // Largest change of any watched pair's separation since the listing, bounded from the
  // disks' displacements (NaN or inf when a position is).
  double separationChangeBound(const NearPairsFrame& f) const;

 private:
  int firstRow_ = -1, lastRow_ = -1;
  int64_t listBuild_ = -1, lastPass_ = -2;
  double Lx_ = 0;
  size_t pairCount_ = 0;
  double skin_ = 0, margin_ = 0;
  int64_t listedAt_ = 0;  // `updates` when listed
  // The disks the rows' pairs touch, [watchBegin_, watchEnd_) and, across a Lees-Edwards
  // seam, row 0's [seamBegin_, seamEnd_); their positions and the image when listed.
  int32_t watchBegin_ = 0, watchEnd_ = 0, seamBegin_ = 0, seamEnd_ = 0;
  std::vector<double> x_, y_;
  double strain_ = 0, shift_ = 0, H_ = 0;
  void list(const NearPairsFrame& f, int firstRow, int lastRow);
};

}  // namespace shearlab
