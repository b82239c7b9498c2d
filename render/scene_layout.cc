#include "scene_layout.h"

#include <algorithm>
#include <cmath>

namespace shearlab {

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

FrameLayout layoutFrame(int width, int height, const WorldBounds& world, bool header, bool legend) {
  FrameLayout l;
  l.width = width, l.height = height;
  l.world = world;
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
  const double worldW = world.xMax - world.xMin, worldH = world.yMax - world.yMin;
  l.pixelsPerUnit = std::max(1e-9, std::min(room.w / worldW, room.h / worldH));
  const float boxW = float(worldW * l.pixelsPerUnit), boxH = float(worldH * l.pixelsPerUnit);
  l.box = {std::round(room.x + 0.5f * (room.w - boxW)), std::round(room.y + 0.5f * (room.h - boxH)),
           boxW, boxH};
  return l;
}

}  // namespace shearlab
