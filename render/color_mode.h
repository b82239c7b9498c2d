// A colour mode turns a Snapshot into colours (per disk, per contact, optional arrows) and the
// legend that explains them. It knows the physics and nothing of GL; the renderer draws what
// it returns. New modes plug in through color_mode_registry.h.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "colormaps.h"
#include "engine/run/snapshot.h"
#include "fonts.h"
#include "rgba.h"

namespace shearlab {

struct ContactStyle {
  Rgba color;
  double width = 0;  // full line width in length units (D); 0 = not drawn
};

struct Arrow {
  double x, y, dx, dy;  // tail and vector, length units
  Rgba color;
};

struct ColorBar {
  Colormap map = Colormap::Viridis;
  double lo = 0, hi = 1;
  std::string title;  // quantity and units, e.g. "|V - V^a| / (γ̇ D)"
};

struct LegendEntry {
  enum class Swatch { Disk, Line };
  Swatch swatch = Swatch::Disk;
  Rgba color;
  std::string label;
};

struct Legend {
  std::string title;
  std::optional<ColorBar> bar;
  std::vector<LegendEntry> entries;
  std::vector<std::string> notes;  // one line each, shown under the bar or the entries
};

struct FrameColors {
  std::vector<Rgba> disk;             // one per particle, in Snapshot order
  std::vector<ContactStyle> contact;  // one per Snapshot::contacts entry
  std::vector<Arrow> arrows;
  Legend legend;
};

struct ColorModeOptions {
  bool arrows = false;  // nonaffine: arrows of V - V^a
  double range = 0;     // top of the colour bar (+-range for diverging maps); 0 = per frame
  // How the legend writes mu, phi, gamma_dot, ...: set by the renderer from its font
  // (withSymbols in fonts.h); Ascii for the built-in font.
  Glyphs glyphs = Glyphs::Ascii;
};

class ColorMode {
 public:
  virtual ~ColorMode() = default;
  virtual std::string name() const = 0;
  virtual FrameColors colorize(const Snapshot& snap, const ColorModeOptions& options) const = 0;
};

}  // namespace shearlab
