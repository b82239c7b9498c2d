// Where things go in a frame: a header band for the text overlay, the simulation box (fitted
// with equal x and y scale), and a legend band below it. Pixel coordinates here have their
// origin at the viewport's top-left, y down (as ImGui and PNG rows).
#pragma once
#include <cmath>

#include "engine/run/snapshot.h"

namespace shearlab {

struct PixelRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

struct WorldBounds {
  double xMin = 0, xMax = 1, yMin = 0, yMax = 1;
};

// What a window changes between frames. Only the box's content zooms and pans: the header and
// legend bands stay put. The defaults give the plain frame.
struct ViewOptions {
  double zoom = 1;       // >= 1 magnifies about (centerX, centerY); clamped to [1, 1000]
  double centerX = NAN;  // length units (D); NaN (or not finite) = the box centre
  double centerY = NAN;
  bool periodicImages = false;  // draw the images left and right of [0, Lx], not just [0, Lx]
  bool contacts = true;         // contact segments
  bool rotationMarks = true;    // the radial tick on each disk
  bool walls = true;            // wall grains (kind != 0) and the contacts that touch them
};

// x: the periodic box [0, Lx]; y: every grain, walls included.
WorldBounds snapshotBounds(const Snapshot& s);

struct WorldPoint {
  double x = 0, y = 0;
};

struct FrameLayout {
  int width = 0, height = 0;  // viewport size
  float fontPixels = 13;
  bool showHeader = true, showLegend = true;  // false when asked, or the frame is too small
  PixelRect header, box, legend;              // box: where the scene is drawn (and scissored)
  WorldBounds world;                          // what `box` shows
  WorldBounds cell;          // the periodic box [0, Lx] x the grains' y: `world` by default
  double pixelsPerUnit = 1;  // pixels per length unit (D)
  bool periodicImages = false, walls = true;  // from ViewOptions, so picking matches the picture

  float toPixelX(double x) const { return float(box.x + (x - world.xMin) * pixelsPerUnit); }
  float toPixelY(double y) const { return float(box.y + box.h - (y - world.yMin) * pixelsPerUnit); }
  // The inverses; pixel (col, row) covers [col, col + 1) x [row, row + 1).
  double toWorldX(float px) const { return world.xMin + (px - box.x) / pixelsPerUnit; }
  double toWorldY(float py) const { return world.yMin + (box.y + box.h - py) / pixelsPerUnit; }
  WorldPoint toWorld(float px, float py) const { return {toWorldX(px), toWorldY(py)}; }
  // Where `cell` lands; may reach past `box` when zoomed. Equal to `box` by default.
  PixelRect cellPixels() const;
};

// Font size that stays legible: 13 px (ImGui's built-in font) times round(min(w, h) / 512).
float fontPixelsFor(int width, int height);
// Frames under ~250 px tall (13 px text) drop the text bands rather than squash the box.
// `cell` is the box (snapshotBounds); `view` widens, zooms and pans what `box` shows.
FrameLayout layoutFrame(int width, int height, const WorldBounds& cell, bool header = true,
                        bool legend = true, const ViewOptions& view = {});

// The grain drawn at pixel (px, py) (top-left origin, as toPixelX/Y), across the periodic seam
// and its images; the topmost (last drawn) when disks overlap; -1 if none (or outside the
// scene). Hidden walls are not picked; a colour mode's transparent disks still are.
int pickDisk(const Snapshot& snap, const FrameLayout& layout, float px, float py);

}  // namespace shearlab
