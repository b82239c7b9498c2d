// Neighbour pairs as sets of disk ids, so a cell list can be compared with brute force
// whatever order a rebuild left the disks in.
#pragma once

#include <algorithm>
#include <set>
#include <utility>

#include "engine/physics/neighbors.h"

namespace shearlab {

using IdPairs = std::set<std::pair<int32_t, int32_t>>;

inline IdPairs listedIdPairs(const State& s, const NeighborList& nl) {
  IdPairs out;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int32_t a = s.p.id[i], b = s.p.id[nl.pairs[k].partner];
      out.insert({std::min(a, b), std::max(a, b)});
    }
  return out;
}

inline IdPairs bruteIdPairs(const State& s, double skin, bool periodicY = false) {
  IdPairs out;
  for (const auto& [i, j] : bruteForcePairs(s, skin, periodicY)) {
    const int32_t a = s.p.id[i], b = s.p.id[j];
    out.insert({std::min(a, b), std::max(a, b)});
  }
  return out;
}

}  // namespace shearlab
