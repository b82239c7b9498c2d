// Where things go in a frame: a header band for the text overlay, the simulation box (fitted
// with equal x and y scale), and a legend band below it. Pixel coordinates here have their
// origin at the viewport's top-left, y down (as ImGui and PNG rows).
#pragma once
#include "engine/snapshot.h"

namespace shearlab {

struct PixelRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

struct WorldBounds {
  double xMin = 0, xMax = 1, yMin = 0, yMax = 1;
};

// x: the periodic box [0, Lx]; y: every grain, walls included.
WorldBounds snapshotBounds(const Snapshot& s);

struct FrameLayout {
  int width = 0, height = 0;  // viewport size
  float fontPixels = 13;
  bool showHeader = true, showLegend = true;  // false when asked, or the frame is too small
  PixelRect header, box, legend;
  WorldBounds world;
  double pixelsPerUnit = 1;  // pixels per length unit (D)

  float toPixelX(double x) const { return float(box.x + (x - world.xMin) * pixelsPerUnit); }
  float toPixelY(double y) const { return float(box.y + box.h - (y - world.yMin) * pixelsPerUnit); }
};

// Font size that stays legible: 13 px (ImGui's built-in font) times round(min(w, h) / 512).
float fontPixelsFor(int width, int height);
// Frames under ~250 px tall (13 px text) drop the text bands rather than squash the box.
FrameLayout layoutFrame(int width, int height, const WorldBounds& world, bool header = true,
                        bool legend = true);

}  // namespace shearlab
