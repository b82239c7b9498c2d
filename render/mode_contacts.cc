// contacts: sliding vs rolling contacts as force chains (line width proportional to fn).
#include <algorithm>

#include "builtin_modes.h"
#include "mode_support.h"

namespace shearlab {
namespace {

constexpr double kWidthAtMeanForce = 0.2;  // line width at the mean fn, in D
constexpr double kMinWidth = 0.07;         // in D: weak (often sliding) contacts stay visible
constexpr double kMaxWidth = 0.6;          // in D: a chain never hides the disks it joins

class ContactsMode : public ColorMode {
 public:
  std::string name() const override { return "contacts"; }

  FrameColors colorize(const Snapshot& s, const ColorModeOptions& o) const override {
    FrameColors out;
    out.disk = kindColors(s, palette::kNeutral);
    double sum = 0;
    size_t positive = 0, sliding = 0;
    for (const auto& c : s.contacts) {
      if (c.fn > 0) sum += c.fn, ++positive;
      sliding += c.sliding;
    }
    const double meanFn = positive > 0 ? sum / positive : 1.0;
    const double D = meanFreeDiameter(s);
    out.contact.reserve(s.contacts.size());
    for (const auto& c : s.contacts) {
      const double w = kWidthAtMeanForce * D * std::max(c.fn, 0.0) / meanFn;
      out.contact.push_back({c.sliding ? palette::kSliding : palette::kRolling,
                             std::clamp(w, kMinWidth * D, kMaxWidth * D)});
    }

    Legend& l = out.legend;
    l.title = "contacts (force chains)";
    l.entries = {
        {LegendEntry::Swatch::Line, palette::kSliding,
         withSymbols("sliding |ft| = {mu}_p fn (", o.glyphs) + std::to_string(sliding) + ")"},
        {LegendEntry::Swatch::Line, palette::kRolling,
         withSymbols("rolling |ft| < {mu}_p fn (", o.glyphs) +
             std::to_string(s.contacts.size() - sliding) + ")"},
        wallEntry(),
    };
    if (s.contacts.empty())
      l.notes.push_back("no contacts in this snapshot");
    else
      l.notes.push_back(withSymbols("width {propto} fn: ", o.glyphs) +
                        formatNumber(kWidthAtMeanForce) + " D at mean fn = " +
                        formatNumber(meanFn) + " p D (min " + formatNumber(kMinWidth) + " D)");
    return out;
  }
};

}  // namespace

std::unique_ptr<ColorMode> makeContactsMode() {
  return std::make_unique<ContactsMode>();
}

}  // namespace shearlab
