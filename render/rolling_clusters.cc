#include "rolling_clusters.h"

#include <algorithm>
#include <numeric>

namespace shearlab {
namespace {

struct DisjointSets {
  std::vector<int> parent, size;
  explicit DisjointSets(size_t n) : parent(n), size(n, 1) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

}  // namespace

ClusterLabels rollingContactClusters(const Snapshot& snap, int minSize) {
  const size_t n = snap.size();
  DisjointSets sets(n);
  auto free = [&](int32_t i) { return i >= 0 && size_t(i) < n && snap.kind[i] == 0; };
  for (const auto& c : snap.contacts)
    if (!c.sliding && free(c.i) && free(c.j)) sets.unite(c.i, c.j);

  // Roots of big enough components, largest first (ties keep particle order: deterministic).
  std::vector<int> roots;
  for (size_t i = 0; i < n; ++i)
    if (free(int32_t(i)) && sets.find(int(i)) == int(i) && sets.size[i] >= minSize)
      roots.push_back(int(i));
  std::stable_sort(roots.begin(), roots.end(),
                   [&](int a, int b) { return sets.size[a] > sets.size[b]; });
  std::vector<int> labelOfRoot(n, -1);
  ClusterLabels out;
  for (size_t k = 0; k < roots.size(); ++k) {
    labelOfRoot[roots[k]] = int(k);
    out.sizes.push_back(sets.size[roots[k]]);
  }
  out.label.assign(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (free(int32_t(i))) out.label[i] = labelOfRoot[sets.find(int(i))];
  return out;
}

}  // namespace shearlab
