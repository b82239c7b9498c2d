// Cell list + Verlet skin neighbour list. Each rebuild sorts the particles into cell order
// (row-major, one cell row per strip), which keeps pair loops in cache and lets strips of
// rows be processed in parallel without write conflicts (see contacts.cc). Contact state
// lives beside the pairs and is carried over every rebuild, so history survives.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/physics/near_pairs.h"

#include "engine/physics/state.h"

namespace shearlab {

// One neighbour pair and the state of its contact at the last step, packed so that the pair
// loop reads one stream (32 bytes) instead of seven.
struct PairState {
  int32_t partner;  // j > i in the current particle order
  int8_t image;     // dx = x[j] - x[i] + image * Lx
  uint8_t sliding;  // the Coulomb cap was reached (friction only)
  // Lees-Edwards only (0 otherwise): j seen through the sheared image imageY boxes up, so
  // dx += imageY * offset, dy = y[j] - y[i] + imageY * H, v_j += imageY (U, dH/dt).
  int8_t imageY;
  uint8_t unused;
  double fn;      // normal force; 0 means "not in contact"
  double nx, ny;  // unit normal from owner i to partner j
};
static_assert(sizeof(PairState) == 32, "PairState is meant to pack into 32 bytes");

class NeighborList {
 public:
  // CSR half list in the current particle order: partners j > i of particle i are
  // partner[start[i] .. start[i+1]), with x image dx = x[j] - x[i] + image * Lx. Partners in
  // i's own cell row come first, those in the next row from split[i] on.
  std::vector<int32_t> start;
  std::vector<int32_t> split;
  std::vector<PairState> pairs;
  std::vector<int32_t> owner;     // i of each pair: the force pass runs over pairs, not disks
  std::vector<double> xi;         // tangential spring along t = (-ny, nx) per pair; friction only
  std::vector<int32_t> rowStart;  // particles of cell row r are [rowStart[r], rowStart[r+1])
  // Forces that row r's pairs exert on row r+1, kept apart so that no two rows write the same
  // memory (contacts.cc); zero between steps.
  std::vector<double> carryX, carryY, carryT;
  // The last force pass's contact virial, sum over touching pairs of r_y F (F = f_N n + f_T t
  // on j from i, r = x_j - x_i through the pair's image): what a Lees-Edwards box reads its
  // stress from, summed in the pass (a pass of its own over the pairs cost a quarter of a
  // 30,000-disk step). Summed in a Lees-Edwards box (periodicY) only, NaN otherwise.
  double virialX = 0, virialY = 0;
  // Per thread of the force pass, the pairs that may touch soon (near_pairs.h), listed again
  // after each rebuild. Cleared when the list is read from a checkpoint (`builds` repeats).
  std::vector<NearPairs> near;
  int64_t forcePasses = 0;  // force passes run on this list, by either kernel

  // Reference of the last build for the displacement criterion.
  std::vector<double> x0, y0;
  double time0 = 0;
  double maxContactDistance = 0;  // 2 R_max
  double skin = 0.3;
  int64_t builds = 0;
  // Lees-Edwards box: periodic in y too, the image one box up shifted along x by
  // s.walls.topShift and moving at (topVx, topVy) relative to the box (see lees_edwards.h).
  // Set by the owner; rebuild() then wraps y (and x, v with it) into [0, H).
  bool periodicY = false;

  // Sorts `s.p` into cell order, finds all pairs closer than R_i + R_j + skin (wall-wall
  // pairs excluded) and carries the contact state of surviving pairs over.
  void rebuild(State& s, double skinWidth, bool friction);
  // True once some pair may have come closer than the skin allows since the last build.
  // maxDisp2: largest squared non-affine displacement since the build (see integrators).
  bool stale(double maxDisp2, double gammaDot, double time) const;
  size_t pairCount() const { return pairs.size(); }
  // Fills `owner` from `start` (after a build, or a list restored from a checkpoint).
  void setOwners();
  size_t rows() const { return rowStart.empty() ? 0 : rowStart.size() - 1; }

 private:
  struct Carried {
    int32_t partner;
    double fn, nx, ny, xi;
    uint8_t sliding;
  };
  std::vector<int32_t> order_, newOf_, cellOf_, cellStart_, carriedStart_;
  std::vector<Carried> carried_;
  void carryOver(const std::vector<int32_t>& oldStart, bool friction);
  void restoreCarried(bool friction);
  // Lees-Edwards: i's partners in row 0 seen one box up (i in the top row), or with one row
  // only, every j > i through its nearest image.
  void seamPairs(const State& s, int32_t i, int nxC, double cellW, double cut);
  void oneRowPairs(const State& s, int32_t i);
};

// Every pair (i < j) closer than R_i + R_j + skin by brute force: the reference for tests.
// periodicY: minimum image through the Lees-Edwards images as well.
std::vector<std::pair<int32_t, int32_t>> bruteForcePairs(const State& s, double skin,
                                                         bool periodicY = false);

}  // namespace shearlab
