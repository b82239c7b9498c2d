#include "plot_widget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shearlab {
namespace {

const ImU32 kFrame = IM_COL32(160, 160, 160, 255), kText = IM_COL32(40, 40, 40, 255);
const ImU32 kWindow = IM_COL32(120, 200, 120, 60), kBackground = IM_COL32(255, 255, 255, 255);

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void finish() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) {
      const double pad = std::max(1e-6, 0.05 * std::fabs(hi));
      lo -= pad;
      hi += pad;
    }
  }
};

// The plot area inside the reserved rectangle, leaving room for the title and numbers.
struct Frame {
  ImVec2 a, b;
  Range x, y;
  float px(double v) const { return float(a.x + (v - x.lo) / (x.hi - x.lo) * (b.x - a.x)); }
  float py(double v) const { return float(b.y - (v - y.lo) / (y.hi - y.lo) * (b.y - a.y)); }
};

Frame beginPlot(const char* title, ImVec2 size, ImDrawList*& dl) {
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::Dummy(size);
  dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize();
  Frame f;
  f.a = ImVec2(origin.x + 4.2f * font, origin.y + 1.3f * font);
  f.b = ImVec2(origin.x + size.x - 0.5f * font, origin.y + size.y - 1.3f * font);
  dl->AddRectFilled(f.a, f.b, kBackground);
  dl->AddText(ImVec2(origin.x + 4.2f * font, origin.y), kText, title);
  return f;
}

void drawAxes(ImDrawList* dl, const Frame& f) {
  const float font = ImGui::GetFontSize();
  dl->AddRect(f.a, f.b, kFrame);
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", f.y.hi);
  dl->AddText(ImVec2(f.a.x - 4.0f * font, f.a.y - 0.4f * font), kText, text);
  std::snprintf(text, sizeof text, "%.4g", f.y.lo);
  dl->AddText(ImVec2(f.a.x - 4.0f * font, f.b.y - 0.6f * font), kText, text);
}

void drawXLabels(ImDrawList* dl, const Frame& f, const char* lo, const char* hi) {
  const float font = ImGui::GetFontSize();
  dl->AddText(ImVec2(f.a.x, f.b.y + 0.1f * font), kText, lo);
  const float w = ImGui::CalcTextSize(hi).x;
  dl->AddText(ImVec2(f.b.x - w, f.b.y + 0.1f * font), kText, hi);
}

}  // namespace

void drawLinePlot(const char* title, const std::vector<float>& x,
                  const std::vector<PlotSeries>& series, const std::optional<PlotWindow>& window,
                  const std::vector<PlotMean>& means, ImVec2 size, double markX) {
  ImDrawList* dl = nullptr;
  Frame f = beginPlot(title, size, dl);
  if (x.size() >= 2) {
    f.x.add(x.front());
    f.x.add(x.back());
  }
  for (const PlotSeries& s : series)
    for (float v : s.y) f.y.add(v);
  f.x.finish();
  f.y.finish();
  dl->PushClipRect(f.a, f.b, true);
  if (window)
    dl->AddRectFilled(ImVec2(f.px(window->x0), f.a.y), ImVec2(f.px(window->x1), f.b.y), kWindow);
  for (const PlotMean& m : means) {
    const float y = f.py(m.mean);
    if (std::isfinite(m.error) && window) {
      const ImU32 band = (m.color & 0x00ffffff) | (50u << 24);
      dl->AddRectFilled(ImVec2(f.px(window->x0), f.py(m.mean + m.error)),
                        ImVec2(f.px(window->x1), f.py(m.mean - m.error)), band);
    }
    dl->AddLine(ImVec2(f.a.x, y), ImVec2(f.b.x, y), m.color, 1.0f);
  }
  if (std::isfinite(markX) && markX > f.x.lo)
    dl->AddLine(ImVec2(f.px(markX), f.a.y), ImVec2(f.px(markX), f.b.y), kFrame, 1.0f);
  const size_t n = x.size(), stride = std::max<size_t>(1, n / 1500);
  std::vector<ImVec2> line;
  for (const PlotSeries& s : series) {
    line.clear();
    for (size_t i = 0; i < n && i < s.y.size(); i += stride)
      if (std::isfinite(s.y[i])) line.emplace_back(f.px(x[i]), f.py(s.y[i]));
    if (line.size() >= 2)
      dl->AddPolyline(line.data(), int(line.size()), s.color, ImDrawFlags_None, 1.5f);
  }
  dl->PopClipRect();
  drawAxes(dl, f);
  char lo[32], hi[32];
  std::snprintf(lo, sizeof lo, "strain %.3g", f.x.lo);
  std::snprintf(hi, sizeof hi, "%.3g", f.x.hi);
  drawXLabels(dl, f, lo, hi);
  // Several series: their names after the title, in their colours.
  if (series.size() < 2) return;
  const float font = ImGui::GetFontSize();
  float x0 = f.a.x + ImGui::CalcTextSize(title).x + 0.8f * font;
  for (const PlotSeries& s : series) {
    dl->AddText(ImVec2(x0, f.a.y - 1.3f * font), s.color, s.label.c_str());
    x0 += ImGui::CalcTextSize(s.label.c_str()).x + 0.6f * font;
  }
}

void drawScatterPlot(const char* title, const std::vector<ScatterPoint>& points, ImVec2 size) {
  ImDrawList* dl = nullptr;
  Frame f = beginPlot(title, size, dl);
  for (const ScatterPoint& p : points) {
    if (p.x > 0) f.x.add(std::log10(p.x));
    f.y.add(p.y - (std::isfinite(p.yError) ? p.yError : 0));
    f.y.add(p.y + (std::isfinite(p.yError) ? p.yError : 0));
  }
  if (f.x.lo <= f.x.hi) {
    f.x.lo -= 0.25;
    f.x.hi += 0.25;
  }
  f.x.finish();
  f.y.finish();
  if (points.empty()) dl->AddText(ImVec2(f.a.x + 6, f.a.y + 6), kText, "steady points appear here");
  for (const ScatterPoint& p : points) {
    if (!(p.x > 0)) continue;
    const float x = f.px(std::log10(p.x)), y = f.py(p.y);
    if (std::isfinite(p.yError))
      dl->AddLine(ImVec2(x, f.py(p.y - p.yError)), ImVec2(x, f.py(p.y + p.yError)), p.color, 1.5f);
    dl->AddCircleFilled(ImVec2(x, y), 3.5f, p.color);
  }
  drawAxes(dl, f);
  char lo[32], hi[32];
  std::snprintf(lo, sizeof lo, "%.1e", std::pow(10.0, f.x.lo));
  std::snprintf(hi, sizeof hi, "%.1e", std::pow(10.0, f.x.hi));
  drawXLabels(dl, f, lo, hi);
}

}  // namespace shearlab
