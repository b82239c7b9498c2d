#include "scene_layout.h"

#include <algorithm>
#include <cmath>

namespace shearlab {
namespace {

// Narrows [lo, hi] by `zoom` about `center`; untouched (to the bit) at zoom 1 with no centre.
void zoomAxis(double& lo, double& hi, double zoom, double center) {
  if (zoom == 1 && !std::isfinite(center)) return;
  if (!std::isfinite(center)) center = 0.5 * (lo + hi);
  const double half = 0.5 * (hi - lo) / zoom;
  lo = center - half, hi = center + half;
}

}  // namespace

WorldBounds snapshotBounds(const Snapshot& s) {
  WorldBounds b;
  b.xMin = 0;
  b.xMax = s.Lx > 0 ? s.Lx : 1;
  if (s.size() == 0) {
    b.yMin = s.yBottom;
    b.yMax = s.yTop > s.yBottom ? s.yTop : s.yBottom + 1;
    return b;
  }
  b.yMin = INFINITY, b.yMax = -INFINITY;
  for (size_t i = 0; i < s.size(); ++i) {
    b.yMin = std::min(b.yMin, s.y[i] - s.R[i]);
    b.yMax = std::max(b.yMax, s.y[i] + s.R[i]);
  }
  if (!(b.yMax > b.yMin)) b.yMax = b.yMin + 1;
  return b;
}

float fontPixelsFor(int width, int height) {
  return 13.0f * std::max(1.0f, std::round(std::min(width, height) / 512.0f));
}

PixelRect FrameLayout::cellPixels() const {
  // An axis the view shows whole is `box`'s own, so the default frame is unchanged to the bit.
  PixelRect r = box;
  if (cell.xMin != world.xMin || cell.xMax != world.xMax)
    r.x = toPixelX(cell.xMin), r.w = toPixelX(cell.xMax) - r.x;
  if (cell.yMin != world.yMin || cell.yMax != world.yMax)
    r.y = toPixelY(cell.yMax), r.h = toPixelY(cell.yMin) - r.y;
  return r;
}

FrameLayout layoutFrame(int width, int height, const WorldBounds& cell, bool header, bool legend,
                        const ViewOptions& view) {
  FrameLayout l;
  l.width = width, l.height = height;
  l.cell = cell;
  l.world = cell;
  l.periodicImages = view.periodicImages, l.walls = view.walls;
  if (view.periodicImages) {  // half a box of images on each side
    const double half = 0.5 * (cell.xMax - cell.xMin);
    l.world.xMin -= half, l.world.xMax += half;
  }
  l.fontPixels = fontPixelsFor(width, height);
  const float f = l.fontPixels, pad = 0.5f * f;
  // Frames too small for text (thumbnails) show the box alone.
  if ((header ? 3.0f * f : 0) + (legend ? 6.6f * f : 0) > 0.5f * height) header = legend = false;
  const float headerH = header ? 3.0f * f : pad;  // two lines of text
  const float legendH = legend ? 6.6f * f : pad;  // title, bar or entries, ticks, two notes
  l.header = {0, 0, float(width), headerH};
  l.showHeader = header, l.showLegend = legend;
  l.legend = {0, float(height) - legendH, float(width), legendH};
  const PixelRect room = {pad, headerH, float(width) - 2 * pad, float(height) - headerH - legendH};
  const double worldW = l.world.xMax - l.world.xMin, worldH = l.world.yMax - l.world.yMin;
  l.pixelsPerUnit = std::max(1e-9, std::min(room.w / worldW, room.h / worldH));
  const float boxW = float(worldW * l.pixelsPerUnit), boxH = float(worldH * l.pixelsPerUnit);
  l.box = {std::round(room.x + 0.5f * (room.w - boxW)), std::round(room.y + 0.5f * (room.h - boxH)),
           boxW, boxH};
  // The box keeps its place and size; zooming narrows the world it shows.
  const double zoom = view.zoom >= 1 ? std::min(view.zoom, 1000.0) : 1;  // NaN too
  zoomAxis(l.world.xMin, l.world.xMax, zoom, view.centerX);
  zoomAxis(l.world.yMin, l.world.yMax, zoom, view.centerY);
  l.pixelsPerUnit *= zoom;
  return l;
}

int pickDisk(const Snapshot& s, const FrameLayout& l, float px, float py) {
  if (!l.box.contains(px, py)) return -1;
  const WorldPoint p = l.toWorld(px, py);
  // Without images only [0, Lx] is drawn: the rest of the box is scissored away.
  if (!l.periodicImages && !(p.x >= l.cell.xMin && p.x <= l.cell.xMax)) return -1;
  const double Lx = l.cell.xMax - l.cell.xMin;
  const bool haveKind = s.kind.size() == s.size();
  for (size_t i = s.size(); i-- > 0;) {  // the last drawn is on top
    if (!l.walls && haveKind && s.kind[i] != 0) continue;
    double dx = p.x - s.x[i];
    dx -= Lx * std::round(dx / Lx);
    const double dy = p.y - s.y[i];
    if (dx * dx + dy * dy <= s.R[i] * s.R[i]) return int(i);
  }
  return -1;
}

}  // namespace shearlab
