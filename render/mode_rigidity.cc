// rigidity: pebble-game rigid clusters (engine/analysis/rigidity.h). One colour per rigid
// cluster, the largest always the same colour, floppy disks and rattlers light grey; sliding
// contacts are drawn, since slip lines are what separates the blocks, and overconstrained
// (redundant) contacts are marked.
#include <algorithm>

#include "builtin_modes.h"
#include "engine/analysis/rigidity.h"
#include "mode_support.h"

namespace shearlab {
namespace {

constexpr Rgba kLargest = Rgba::hex(0x332288);  // Tol indigo: the largest cluster, every frame
// The rest of Tol's "muted" palette for the other clusters.
constexpr Rgba kOthers[] = {
    Rgba::hex(0xddcc77), Rgba::hex(0x117733), Rgba::hex(0x88ccee), Rgba::hex(0xcc6677),
    Rgba::hex(0x44aa99), Rgba::hex(0x999933), Rgba::hex(0xaa4499), Rgba::hex(0x882255),
};
constexpr int kOtherColors = sizeof(kOthers) / sizeof(kOthers[0]);
constexpr Rgba kRedundant = Rgba::hex(0x000000);
constexpr double kSlidingWidth = 0.07;    // in D
constexpr double kRedundantWidth = 0.14;  // in D: wider than a slip line, so both read
constexpr int32_t kMinColoredDisks = 3;   // smaller clusters, unless held by a wall, stay grey

bool colored(const RigidClusterInfo& c) {
  return c.disks >= kMinColoredDisks || ((c.bottom || c.top) && c.disks > 0);
}

// Largest cluster fixed; the others greedily take the least used colour no touching cluster has.
std::vector<Rgba> clusterColors(const Snapshot& s, const RigidityResult& r) {
  const size_t k = r.clusters.size();
  std::vector<std::vector<int>> touching(k);
  for (const auto& ct : s.contacts) {
    const int a = r.cluster[ct.i], b = r.cluster[ct.j];
    if (a >= 0 && b >= 0 && a != b) touching[a].push_back(b), touching[b].push_back(a);
  }
  std::vector<int> color(k, -1);
  std::vector<Rgba> out(k, kLargest);
  int uses[kOtherColors] = {};
  for (size_t q = 1; q < k; ++q) {
    bool taken[kOtherColors] = {};
    for (int n : touching[q])
      if (color[n] >= 0) taken[color[n]] = true;
    int best = -1;
    for (int p = 0; p < kOtherColors; ++p)
      if (!taken[p] && (best < 0 || uses[p] < uses[best])) best = p;
    if (best < 0) best = int(q % kOtherColors);
    color[q] = best;
    ++uses[best];
    out[q] = kOthers[best];
  }
  return out;
}

class RigidityMode : public ColorMode {
 public:
  std::string name() const override { return "rigidity"; }

  FrameColors colorize(const Snapshot& s, const ColorModeOptions& o) const override {
    const RigidityResult r = analyseRigidity(rigidityInput(s));
    const std::vector<Rgba> color = clusterColors(s, r);
    FrameColors out;
    out.disk = kindColors(s, palette::kNeutral);
    for (size_t i = 0; i < s.size(); ++i) {
      const int c = r.cluster[i];
      if (!isWall(s, i) && c >= 0 && colored(r.clusters[c])) out.disk[i] = color[c];
    }
    const double D = meanFreeDiameter(s);
    out.contact.reserve(s.contacts.size());
    for (size_t q = 0; q < s.contacts.size(); ++q) {
      if (r.redundant[q])
        out.contact.push_back({kRedundant, kRedundantWidth * D});
      else if (r.friction && s.contacts[q].sliding)  // at mu_p = 0 every contact "slides"
        out.contact.push_back({palette::kSliding, kSlidingWidth * D});
      else
        out.contact.push_back({});
    }

    Legend& l = out.legend;
    const int64_t big = r.clustersWithAtLeast(kMinColoredDisks);
    // Two rows of entries and two notes fit the legend band: no entry for the walls (grey in
    // every mode) or for the clusters after the largest.
    l.title = "rigid clusters: " + std::to_string(big) + withSymbols(" of {ge} 3 disks", o.glyphs) +
              (r.spanning() ? ", one spans the gap" : "");
    if (!r.clusters.empty() && colored(r.clusters[0]))
      l.entries.push_back({LegendEntry::Swatch::Disk, kLargest,
                           "largest: " + std::to_string(r.clusters[0].disks) + " (" +
                               formatNumber(100 * r.largestShare()) + "%)"});
    l.entries.push_back({LegendEntry::Swatch::Disk, palette::kNeutral, "floppy"});
    if (r.friction) l.entries.push_back({LegendEntry::Swatch::Line, palette::kSliding, "sliding"});
    l.entries.push_back({LegendEntry::Swatch::Line, kRedundant, "overconstrained"});
    // Notes are at most 54 characters (the legend band): short words, numbers up to 5 digits.
    l.notes.push_back(
        r.friction ? "(3,3) game: 3 dof/disk, rolling 2 bars, sliding 1"
                   : withSymbols("{mu}_p = 0: (2,3) game, 2 dof/disk, 1 bar/contact", o.glyphs));
    l.notes.push_back(std::to_string(r.independent) + " indep. + " +
                      std::to_string(r.redundantBars) + " redundant bars; floppy " +
                      std::to_string(r.floppyModes));
    return out;
  }
};

}  // namespace

std::unique_ptr<ColorMode> makeRigidityMode() {
  return std::make_unique<RigidityMode>();
}

}  // namespace shearlab
