// Rolling-contact clusters: connected components of the rolling (non-sliding) contacts among
// free disks: the cheap every-frame view. Rigid clusters need constraint counting
// (engine/analysis/rigidity.h, colour mode `rigidity`).
#pragma once
#include <vector>

#include "engine/run/snapshot.h"

namespace shearlab {

struct ClusterLabels {
  std::vector<int> label;  // per particle: cluster index, or -1 (walls, disks in no cluster)
  std::vector<int> sizes;  // disks per cluster, largest first (index = label)
};

// Clusters of at least `minSize` disks (smaller components are labelled -1).
ClusterLabels rollingContactClusters(const Snapshot& snap, int minSize = 2);

}  // namespace shearlab
