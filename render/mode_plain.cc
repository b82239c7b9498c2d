// plain: free disks in one colour, walls grey; no contacts.
#include "builtin_modes.h"
#include "mode_support.h"

namespace shearlab {
namespace {

class PlainMode : public ColorMode {
 public:
  std::string name() const override { return "plain"; }
  FrameColors colorize(const Snapshot& s, const ColorModeOptions&) const override {
    FrameColors out;
    out.disk = kindColors(s, palette::kPlain);
    out.contact.assign(s.contacts.size(), ContactStyle{});
    out.legend.title = "disks";
    out.legend.entries = {{LegendEntry::Swatch::Disk, palette::kPlain, "free disks"}, wallEntry()};
    return out;
  }
};

}  // namespace

std::unique_ptr<ColorMode> makePlainMode() {
  return std::make_unique<PlainMode>();
}

}  // namespace shearlab
