#include "plot.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "fonts.h"

namespace shearlab {
namespace {

// The text font (fonts.h) rasterised into an alpha atlas, one per text scale; no ImGui context
// is needed. The TrueType font is rasterised at the scale's size, the built-in one at 13 px and
// drawn `scale` times larger.
struct Font {
  ImFontAtlas atlas;
  ImFont* font = nullptr;
  Glyphs glyphs = Glyphs::Ascii;
  int magnify = 1;  // pixels per atlas pixel
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;
  explicit Font(int scale) {
    font = addShearlabFont(atlas, 13.0f * float(scale), &glyphs);
    if (glyphs == Glyphs::Ascii) {  // rebuilt at the built-in font's own size
      atlas.Clear();
      font = addShearlabFont(atlas, 13.0f, &glyphs, "");
      magnify = scale;
    }
    atlas.GetTexDataAsAlpha8(&pixels, &width, &height);
  }
};

const Font& font(int scale) {
  static std::mutex m;
  static std::map<int, std::unique_ptr<Font>> fonts;
  std::lock_guard<std::mutex> lock(m);
  std::unique_ptr<Font>& f = fonts[scale];
  if (!f) f = std::make_unique<Font>(scale);
  return *f;
}

class Canvas {
 public:
  explicit Canvas(int w, int h) : image_(w, h) {
    for (size_t k = 0; k < image_.pixels.size(); ++k) image_.pixels[k] = 255;
  }
  RgbaImage& image() { return image_; }

  void blend(int x, int y, Rgba c, float alpha) {
    if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
    const float a = alpha * static_cast<float>(c.a) / 255.f;
    uint8_t* p = &image_.pixels[(static_cast<size_t>(y) * image_.width + x) * 4];
    p[0] = static_cast<uint8_t>(p[0] + (c.r - p[0]) * a + 0.5f);
    p[1] = static_cast<uint8_t>(p[1] + (c.g - p[1]) * a + 0.5f);
    p[2] = static_cast<uint8_t>(p[2] + (c.b - p[2]) * a + 0.5f);
    p[3] = 255;
  }
  void fill(int x0, int y0, int x1, int y1, Rgba c) {
    for (int y = std::max(0, y0); y < std::min(image_.height, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(image_.width, x1); ++x) blend(x, y, c, 1);
  }
  // A line `width` pixels wide, stamped along its length (dash > 0: on/off pixels).
  void line(double x0, double y0, double x1, double y1, Rgba c, double width, int dash = 0) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
    const double r = width / 2;
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      if (dash > 0 && static_cast<int>(t * len / dash) % 2 == 1) continue;
      const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
      for (int py = static_cast<int>(std::floor(y - r)); py <= static_cast<int>(std::ceil(y + r));
           ++py)
        for (int px = static_cast<int>(std::floor(x - r)); px <= static_cast<int>(std::ceil(x + r));
             ++px) {
          const double d = std::hypot(px + 0.5 - x, py + 0.5 - y);
          if (d < r + 0.5) blend(px, py, c, static_cast<float>(std::min(1.0, r + 0.5 - d)));
        }
    }
  }
  // UTF-8 text with its top-left corner at (x, y), `scale` times the font's 13 px; returns its
  // width.
  int text(int x, int y, const std::string& s, Rgba c, int scale = 1) {
    const Font& f = font(scale);
    const int m = f.magnify;
    float pen = static_cast<float>(x);
    forEachCodepoint(s, [&](unsigned cp) {
      const ImFontGlyph* g = f.font->FindGlyph(static_cast<ImWchar>(cp));
      if (!g) return;
      const int gw = static_cast<int>(std::lround((g->U1 - g->U0) * f.width));
      const int gh = static_cast<int>(std::lround((g->V1 - g->V0) * f.height));
      const int u0 = static_cast<int>(std::lround(g->U0 * f.width));
      const int v0 = static_cast<int>(std::lround(g->V0 * f.height));
      const int left = static_cast<int>(std::lround(pen + g->X0 * m));
      const int top = y + static_cast<int>(std::lround(g->Y0 * m));
      for (int gy = 0; gy < gh * m; ++gy)
        for (int gx = 0; gx < gw * m; ++gx) {
          const unsigned char a = f.pixels[(v0 + gy / m) * f.width + u0 + gx / m];
          if (a) blend(left + gx, top + gy, c, a / 255.f);
        }
      pen += g->AdvanceX * m;
    });
    return static_cast<int>(pen) - x;
  }
  static int textWidth(const std::string& s, int scale = 1) {
    const Font& f = font(scale);
    float w = 0;
    forEachCodepoint(s, [&](unsigned cp) {
      if (const ImFontGlyph* g = f.font->FindGlyph(static_cast<ImWchar>(cp)))
        w += g->AdvanceX * f.magnify;
    });
    return static_cast<int>(w);
  }

 private:
  RgbaImage image_;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// About `n` round tick values covering [lo, hi].
std::vector<double> ticks(double lo, double hi, int n) {
  const double raw = (hi - lo) / n, mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    out.push_back(std::abs(t) < 1e-12 * step ? 0 : t);
  return out;
}

const Rgba kInk = Rgba::hex(0x202020), kGrid = Rgba::hex(0xe4e4e4),
           kShade = Rgba::hex(0x9ec9ff, 90);

}  // namespace

Glyphs plotGlyphs() {
  return font(1).glyphs;
}

RgbaImage drawPlot(const PlotSpec& spec) {
  if (spec.width < 200 || spec.height < 200)
    throw std::invalid_argument("a plot needs at least 200x200 pixels");
  if (spec.panels.empty()) throw std::invalid_argument("nothing to plot");
  const int scale = std::max(1, std::min(spec.width, spec.height) / 700);
  const int lineH = 15 * scale;
  Canvas c(spec.width, spec.height);
  const int left = 9 * Canvas::textWidth("-0.0000e+00", scale) / 10 + 12 * scale,
            right = 14 * scale, top = 2 * lineH + 8 * scale, bottom = 3 * lineH + 8 * scale;
  const int gap = lineH / 2;
  const int n = static_cast<int>(spec.panels.size());
  const double panelH = static_cast<double>(spec.height - top - bottom - gap * (n - 1)) / n;
  if (panelH < 2 * lineH) throw std::invalid_argument("the plot is too small for its panels");

  double xlo = INFINITY, xhi = -INFINITY;
  for (const auto& p : spec.panels)
    for (const auto& s : p.series)
      for (const double x : s.x) xlo = std::min(xlo, x), xhi = std::max(xhi, x);
  if (!(xhi > xlo)) xlo = 0, xhi = std::isfinite(xlo) ? xlo + 1 : 1;
  const int plotW = spec.width - left - right;
  auto px = [&](double x) { return left + (x - xlo) / (xhi - xlo) * plotW; };

  c.text(left, 4 * scale, spec.title, kInk, scale);
  for (int k = 0; k < n; ++k) {
    const PlotPanel& p = spec.panels[k];
    const int y0 = top + static_cast<int>(k * (panelH + gap)),
              y1 = top + static_cast<int>(k * (panelH + gap) + panelH);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : p.series)
      for (const double y : s.y)
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
    for (const auto& m : p.marks)
      if (std::isfinite(m.y)) lo = std::min(lo, m.y), hi = std::max(hi, m.y);
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) lo -= 0.5, hi += 0.5;
    const double pad = 0.08 * (hi - lo);
    lo -= pad, hi += pad;
    auto py = [&](double y) { return y1 - (y - lo) / (hi - lo) * (y1 - y0); };

    if (std::isfinite(spec.shadeLo) && std::isfinite(spec.shadeHi))
      c.fill(static_cast<int>(px(std::max(xlo, spec.shadeLo))), y0,
             static_cast<int>(px(std::min(xhi, spec.shadeHi))), y1, kShade);
    for (const double t : ticks(lo, hi, 4)) {
      const double y = py(t);
      c.line(left, y, left + plotW, y, kGrid, 1);
      const std::string label = number(t);
      c.text(left - 6 * scale - Canvas::textWidth(label, scale), static_cast<int>(y) - 6 * scale,
             label, kInk, scale);
    }
    for (const double t : ticks(xlo, xhi, 8)) {
      c.line(px(t), y0, px(t), y1, kGrid, 1);
      if (k == n - 1) {
        const std::string label = number(t);
        c.text(static_cast<int>(px(t)) - Canvas::textWidth(label, scale) / 2, y1 + 4 * scale, label,
               kInk, scale);
      }
    }
    for (const auto& m : p.marks)
      if (std::isfinite(m.y))
        c.line(left, py(m.y), left + plotW, py(m.y), m.color, 1.5 * scale, 6 * scale);
    for (const auto& s : p.series)
      for (size_t i = 1; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.y[i - 1]) && std::isfinite(s.y[i]))
          c.line(px(s.x[i - 1]), py(s.y[i - 1]), px(s.x[i]), py(s.y[i]), s.color, 1.5 * scale);
    // Labels of the marks above their lines, on a light box over the data, moved apart when
    // two means are close.
    std::vector<int> used;
    for (const auto& m : p.marks) {
      if (!std::isfinite(m.y)) continue;
      int labelTop = static_cast<int>(py(m.y)) - lineH;
      for (int tries = 0, moved = 1; moved && tries < 2 * static_cast<int>(p.marks.size());
           ++tries) {
        moved = 0;
        for (const int u : used)
          if (std::abs(labelTop - u) < lineH) {
            labelTop = labelTop - lineH >= y0 ? u - lineH : u + lineH;
            moved = 1;
          }
      }
      used.push_back(labelTop);
      const int w = Canvas::textWidth(m.label, scale);
      c.fill(left + plotW - w - 6 * scale, labelTop - scale, left + plotW - 2 * scale,
             labelTop + lineH - 2 * scale, Rgba::hex(0xffffff, 200));
      c.text(left + plotW - w - 4 * scale, labelTop, m.label, m.color, scale);
    }
    // Frame, then the title and the names of several series as a legend.
    c.line(left, y0, left + plotW, y0, kInk, 1);
    c.line(left, y1, left + plotW, y1, kInk, 1);
    c.line(left, y0, left, y1, kInk, 1);
    c.line(left + plotW, y0, left + plotW, y1, kInk, 1);
    c.fill(left + 2 * scale, y0 + 2 * scale, left + 10 * scale + Canvas::textWidth(p.title, scale),
           y0 + 4 * scale + lineH, Rgba::hex(0xffffff, 200));
    int at = left + 6 * scale + c.text(left + 6 * scale, y0 + 4 * scale, p.title, kInk, scale);
    if (p.series.size() > 1)
      for (const auto& s : p.series) {
        at += 12 * scale;
        c.line(at, y0 + 4 * scale + lineH / 2, at + 16 * scale, y0 + 4 * scale + lineH / 2, s.color,
               2 * scale);
        at += 20 * scale;
        at += c.text(at, y0 + 4 * scale, s.name, s.color, scale);
      }
  }
  const int yAxis = spec.height - bottom + lineH + 8 * scale;
  c.text(left + plotW / 2 - Canvas::textWidth(spec.xLabel, scale) / 2, yAxis, spec.xLabel, kInk,
         scale);
  if (!spec.shadeLabel.empty()) {
    c.fill(left, yAxis + lineH + 2 * scale, left + 16 * scale, yAxis + 2 * lineH, kShade);
    c.text(left + 22 * scale, yAxis + lineH + 2 * scale, spec.shadeLabel, kInk, scale);
  }
  return std::move(c.image());
}

}  // namespace shearlab
