#include "legend.h"

#include <algorithm>

#include "imgui.h"
#include "mode_support.h"

namespace shearlab {
namespace {

ImU32 toImGui(Rgba c) {
  return IM_COL32(c.r, c.g, c.b, c.a);
}

struct Pen {
  ImDrawList& draw;
  ImFont& font;
  float f;  // font size in pixels

  float textWidth(const std::string& s) const {
    return font.CalcTextSizeA(f, 1e9f, 0, s.c_str()).x;
  }
  void text(float x, float y, const std::string& s) const {
    draw.AddText(&font, f, ImVec2(x, y), toImGui(kTextColor), s.c_str());
  }
};

// A swatch and its label; returns the width used.
float drawEntry(const Pen& pen, float x, float y, const LegendEntry& e) {
  const float f = pen.f, cy = y + 0.5f * f;
  float swatch = 0;
  if (e.swatch == LegendEntry::Swatch::Disk) {
    const float r = 0.45f * f;
    pen.draw.AddCircleFilled(ImVec2(x + r, cy), r, toImGui(e.color), 24);
    pen.draw.AddCircle(ImVec2(x + r, cy), r, IM_COL32(80, 80, 80, 255), 24, 1.0f);
    swatch = 2 * r;
  } else {
    swatch = 1.8f * f;
    pen.draw.AddLine(ImVec2(x, cy), ImVec2(x + swatch, cy), toImGui(e.color), 0.35f * f);
  }
  pen.text(x + swatch + 0.4f * f, y, e.label);
  return swatch + 0.4f * f + pen.textWidth(e.label);
}

// Entries left to right from (x, y), wrapping at `right`; returns the y below the last row.
float drawEntries(const Pen& pen, float x0, float y, float right,
                  const std::vector<LegendEntry>& entries, float rowHeight) {
  float x = x0;
  for (const auto& e : entries) {
    const float need = 2.5f * pen.f + pen.textWidth(e.label);
    if (x > x0 && x + need > right) x = x0, y += rowHeight;
    x += drawEntry(pen, x, y, e) + 1.5f * pen.f;
  }
  return y + rowHeight;
}

void drawColorBar(const Pen& pen, const ColorBar& bar, float x, float y, float width) {
  const float h = 1.0f * pen.f;
  constexpr int kSteps = 64;
  for (int k = 0; k < kSteps; ++k) {
    const float xa = x + width * k / kSteps, xb = x + width * (k + 1) / kSteps;
    const ImU32 a = toImGui(sampleColormap(bar.map, (k + 0.0) / kSteps));
    const ImU32 b = toImGui(sampleColormap(bar.map, (k + 1.0) / kSteps));
    pen.draw.AddRectFilledMultiColor(ImVec2(xa, y), ImVec2(xb + 0.5f, y + h), a, b, b, a);
  }
  pen.draw.AddRect(ImVec2(x, y), ImVec2(x + width, y + h), IM_COL32(60, 60, 60, 255));
  // Ticks at both ends and the middle, labelled below.
  for (int k = 0; k <= 2; ++k) {
    const double value = bar.lo + 0.5 * k * (bar.hi - bar.lo);
    const float tx = x + 0.5f * k * width;
    pen.draw.AddLine(ImVec2(tx, y + h), ImVec2(tx, y + h + 0.3f * pen.f), IM_COL32(60, 60, 60, 255),
                     1.0f);
    const std::string label = formatNumber(std::abs(value) < 1e-12 ? 0.0 : value);
    const float w = pen.textWidth(label);
    pen.text(tx - 0.5f * w, y + h + 0.35f * pen.f, label);
  }
}

}  // namespace

void drawLegend(ImDrawList& draw, ImFont& font, const Legend& legend, const FrameLayout& layout,
                float originX, float originY) {
  const float f = layout.fontPixels, row = 1.3f * f;
  const Pen pen{draw, font, f};
  const float x0 = originX + layout.legend.x + f;
  const float right = originX + layout.legend.x + layout.legend.w - f;
  float y = originY + layout.legend.y + 0.3f * f;

  std::string title = legend.title;
  if (legend.bar) title += ":  " + legend.bar->title;
  pen.text(x0, y, title);
  y += row;

  if (legend.bar) {
    float entriesWidth = 0;
    for (const auto& e : legend.entries) entriesWidth += 4.0f * f + pen.textWidth(e.label);
    const float barWidth = std::max(6 * f, std::min(28 * f, right - x0 - entriesWidth));
    drawColorBar(pen, *legend.bar, x0, y, barWidth);
    drawEntries(pen, x0 + barWidth + 2.0f * f, y, right, legend.entries, row);
    y += 2.4f * f;
  } else {
    y = drawEntries(pen, x0, y, right, legend.entries, row);
  }
  for (const auto& note : legend.notes) {
    pen.text(x0, y, note);
    y += row;
  }
}

}  // namespace shearlab
