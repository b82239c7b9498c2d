// clusters: one colour per cluster, from any labeler (rolling-contact clusters; the pebble-game
// rigid clusters have their own mode, mode_rigidity.cc). Neighbouring clusters get different
// colours where the palette allows.
#include <algorithm>

#include "builtin_modes.h"
#include "mode_support.h"

namespace shearlab {
namespace {

// Paul Tol's "muted" qualitative palette: distinct for colour-blind readers.
constexpr Rgba kClusterPalette[] = {
    Rgba::hex(0xcc6677), Rgba::hex(0x332288), Rgba::hex(0xddcc77),
    Rgba::hex(0x117733), Rgba::hex(0x88ccee), Rgba::hex(0x882255),
    Rgba::hex(0x44aa99), Rgba::hex(0x999933), Rgba::hex(0xaa4499),
};
constexpr int kPaletteSize = sizeof(kClusterPalette) / sizeof(kClusterPalette[0]);
constexpr double kBondWidth = 0.06;  // contacts inside a cluster, in D
constexpr size_t kLegendClusters = 4;

// Greedy colouring, largest cluster first: among the colours no touching cluster has, the one
// fewest clusters have so far (so up to 9 clusters all differ).
std::vector<int> clusterColors(const Snapshot& s, const ClusterLabels& c) {
  const size_t k = c.sizes.size();
  std::vector<std::vector<int>> touching(k);
  for (const auto& ct : s.contacts) {
    const int a = c.label[ct.i], b = c.label[ct.j];
    if (a >= 0 && b >= 0 && a != b) touching[a].push_back(b), touching[b].push_back(a);
  }
  std::vector<int> color(k, -1);
  int uses[kPaletteSize] = {};
  for (size_t q = 0; q < k; ++q) {
    bool taken[kPaletteSize] = {};
    for (int n : touching[q])
      if (color[n] >= 0) taken[color[n]] = true;
    int best = -1;
    for (int p = 0; p < kPaletteSize; ++p)
      if (!taken[p] && (best < 0 || uses[p] < uses[best])) best = p;
    if (best < 0) best = int(q % kPaletteSize);  // every colour touches: repeat one
    color[q] = best;
    ++uses[best];
  }
  return color;
}

class ClustersMode : public ColorMode {
 public:
  ClustersMode(std::string name, ClusterLabeler labeler, std::string title,
               std::vector<std::string> notes)
      : name_(std::move(name)),
        labeler_(std::move(labeler)),
        title_(std::move(title)),
        notes_(std::move(notes)) {}
  std::string name() const override { return name_; }

  FrameColors colorize(const Snapshot& s, const ColorModeOptions& o) const override {
    const ClusterLabels clusters = labeler_(s);
    const std::vector<int> color = clusterColors(s, clusters);
    FrameColors out;
    out.disk = kindColors(s, palette::kNeutral);
    for (size_t i = 0; i < s.size(); ++i)
      if (clusters.label[i] >= 0) out.disk[i] = kClusterPalette[color[clusters.label[i]]];
    const double D = meanFreeDiameter(s);
    out.contact.reserve(s.contacts.size());
    for (const auto& c : s.contacts) {
      const bool bond = clusters.label[c.i] >= 0 && clusters.label[c.i] == clusters.label[c.j];
      out.contact.push_back(bond ? ContactStyle{palette::kBond, kBondWidth * D} : ContactStyle{});
    }

    Legend& l = out.legend;
    size_t clustered = 0;
    for (int size : clusters.sizes) clustered += size_t(size);
    l.title = title_ + ": " + std::to_string(clusters.sizes.size()) +
              withSymbols(" of {ge} 2 disks (", o.glyphs) + std::to_string(clustered) + " disks)";
    for (size_t q = 0; q < std::min(kLegendClusters, clusters.sizes.size()); ++q)
      l.entries.push_back({LegendEntry::Swatch::Disk, kClusterPalette[color[q]],
                           std::to_string(clusters.sizes[q]) + " disks"});
    l.entries.push_back({LegendEntry::Swatch::Disk, palette::kNeutral, "in no cluster"});
    l.entries.push_back(wallEntry());
    l.notes = notes_;  // at most two lines fit under two rows of entries
    return out;
  }

 private:
  std::string name_;
  ClusterLabeler labeler_;
  std::string title_;
  std::vector<std::string> notes_;
};

}  // namespace

std::unique_ptr<ColorMode> makeClustersMode(std::string name, ClusterLabeler labeler,
                                            std::string title, std::vector<std::string> notes) {
  return std::make_unique<ClustersMode>(std::move(name), std::move(labeler), std::move(title),
                                        std::move(notes));
}

std::unique_ptr<ColorMode> makeRollingClustersMode() {
  return makeClustersMode("clusters",
                          [](const Snapshot& s) { return rollingContactClusters(s, 2); },
                          "rolling-contact clusters",
                          {"free disks joined by rolling (non-sliding) contacts",
                           "not rigid clusters: for those, --color rigidity"});
}

}  // namespace shearlab
