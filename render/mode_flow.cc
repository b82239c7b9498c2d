// nonaffine and rotation: disk colour by the departure from the affine shear flow
// V^a = gamma_dot (y - yBottom) x_hat, omega^a = -gamma_dot / 2.
#include <algorithm>
#include <cmath>

#include "builtin_modes.h"
#include "mode_support.h"

namespace shearlab {
namespace {

constexpr double kMaxArrow = 2.0;  // arrow length cap, in D (at 2x the top of the bar)

class NonaffineMode : public ColorMode {
 public:
  std::string name() const override { return "nonaffine"; }

  FrameColors colorize(const Snapshot& s, const ColorModeOptions& o) const override {
    const double D = meanFreeDiameter(s), scale = rateScale(s) * D;
    std::vector<double> dvx(s.size()), dvy(s.size()), mags;
    for (size_t i = 0; i < s.size(); ++i) {
      if (isWall(s, i)) continue;
      dvx[i] = (s.vx[i] - s.gammaDot * (s.y[i] - s.yBottom)) / scale;
      dvy[i] = s.vy[i] / scale;
      mags.push_back(std::hypot(dvx[i], dvy[i]));
    }
    const double top = colorRange(o, mags);

    FrameColors out;
    out.disk = kindColors(s, palette::kNeutral);
    for (size_t i = 0; i < s.size(); ++i) {
      if (isWall(s, i)) continue;
      out.disk[i] = sampleColormap(Colormap::Viridis, std::hypot(dvx[i], dvy[i]) / top);
      if (o.arrows) {
        double ax = dvx[i] / top * D, ay = dvy[i] / top * D;
        const double len = std::hypot(ax, ay);
        if (len > kMaxArrow * D) ax *= kMaxArrow * D / len, ay *= kMaxArrow * D / len;
        out.arrows.push_back({s.x[i], s.y[i], ax, ay, palette::kArrow});
      }
    }

    Legend& l = out.legend;
    l.title = "non-affine velocity";
    l.bar = ColorBar{
        Colormap::Viridis, 0, top,
        withSymbols(isSheared(s) ? "|V - V^a| / ({gamma_dot} D)" : "|V - V^a|  [D p / {eta}0]",
                    o.glyphs)};
    l.entries = {wallEntry()};
    l.notes.push_back(withSymbols(isSheared(s) ? "V^a = {gamma_dot} (y - y_bottom) x: affine shear"
                                               : "{gamma_dot} = 0: V^a = 0 and normalised by 1",
                                  o.glyphs));
    l.notes.push_back(o.arrows ? "arrows: V - V^a, 1 D long at " + formatNumber(top)
                               : "colours clamped above " + formatNumber(top));
    return out;
  }
};

class RotationMode : public ColorMode {
 public:
  std::string name() const override { return "rotation"; }

  FrameColors colorize(const Snapshot& s, const ColorModeOptions& o) const override {
    const double affine = -s.gammaDot / 2, scale = rateScale(s);
    std::vector<double> value(s.size()), mags;
    for (size_t i = 0; i < s.size(); ++i) {
      if (isWall(s, i)) continue;
      value[i] = (s.w[i] - affine) / scale;
      mags.push_back(std::abs(value[i]));
    }
    const double top = colorRange(o, mags);

    FrameColors out;
    out.disk = kindColors(s, palette::kNeutral);
    for (size_t i = 0; i < s.size(); ++i)
      if (!isWall(s, i))
        out.disk[i] = sampleColormap(Colormap::CoolWarm, 0.5 + 0.5 * value[i] / top);

    Legend& l = out.legend;
    l.title = "spin";
    l.bar = ColorBar{
        Colormap::CoolWarm, -top, top,
        withSymbols(isSheared(s) ? "({omega} - {omega}^a) / {gamma_dot}" : "{omega}  [p / {eta}0]",
                    o.glyphs)};
    l.entries = {wallEntry()};
    l.notes.push_back(withSymbols(isSheared(s)
                                      ? "{omega}^a = -{gamma_dot} / 2: the affine spin"
                                      : "{gamma_dot} = 0: {omega}^a = 0 and normalised by 1",
                                  o.glyphs));
    l.notes.push_back(
        withSymbols("red: counter-clockwise, blue: clockwise (clamped {pm}", o.glyphs) +
        formatNumber(top) + ")");
    return out;
  }
};

}  // namespace

std::unique_ptr<ColorMode> makeNonaffineMode() {
  return std::make_unique<NonaffineMode>();
}
std::unique_ptr<ColorMode> makeRotationMode() {
  return std::make_unique<RotationMode>();
}

}  // namespace shearlab
