// The view controls a window uses (ViewOptions): zoom and pan of the box's content, periodic
// images, what to leave out, and the pixel -> world mapping and picking that go with them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/mode_support.h"
#include "render_fixture.h"

namespace shearlab::testing {
namespace {

constexpr int kSize = 400;
constexpr Rgba kWhite = Rgba::hex(0xffffff);
const Viewport kViewport{0, 0, kSize, kSize};

FrameLayout layoutWith(const Snapshot& s, const ViewOptions& view) {
  RenderOptions o;
  o.view = view;
  return Renderer::layoutFor(s, o, kViewport);
}

RenderOptions withView(const ViewOptions& view) {
  RenderOptions o;
  o.view = view;
  return o;
}

void expectSameRect(const PixelRect& a, const PixelRect& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.h, b.h);
}

// Pixels of the box (less a 2-pixel margin for the outline) within kTolerance of `c`.
size_t countInBox(const RgbaImage& image, const FrameLayout& l, Rgba c) {
  size_t n = 0;
  for (int y = int(l.box.y) + 2; y < int(l.box.y + l.box.h) - 2; ++y)
    for (int x = int(l.box.x) + 2; x < int(l.box.x + l.box.w) - 2; ++x)
      n += colorDistance(image.at(x, y), c) <= kTolerance;
  return n;
}

// First and last column of row `row` inside the box that is not background.
struct InkedRun {
  int first = -1, last = -1;
  int length() const { return first < 0 ? 0 : last - first + 1; }
  double centre() const { return 0.5 * (first + last + 1); }
};
InkedRun inkedRun(const RgbaImage& image, const FrameLayout& l, int row) {
  InkedRun r;
  for (int x = int(l.box.x) + 2; x < int(l.box.x + l.box.w) - 2; ++x)
    if (colorDistance(image.at(x, row), kWhite) > 40) {
      if (r.first < 0) r.first = x;
      r.last = x;
    }
  return r;
}

TEST(RenderView, DefaultViewShowsExactlyTheBox) {
  Snapshot s = emptyBox(8);
  add(s, 2, 2, 0.5);
  const FrameLayout l = layoutWith(s, {});
  EXPECT_EQ(l.world.xMin, l.cell.xMin);
  EXPECT_EQ(l.world.xMax, l.cell.xMax);
  EXPECT_EQ(l.world.yMin, l.cell.yMin);
  EXPECT_EQ(l.world.yMax, l.cell.yMax);
  expectSameRect(l.cellPixels(), l.box);
  ViewOptions odd;  // below 1 or not a number: no zoom
  odd.zoom = 0.3;
  expectSameRect(layoutWith(s, odd).box, l.box);
  EXPECT_EQ(layoutWith(s, odd).pixelsPerUnit, l.pixelsPerUnit);
  odd.zoom = NAN;
  EXPECT_EQ(layoutWith(s, odd).pixelsPerUnit, l.pixelsPerUnit);
}

TEST(RenderView, ZoomTwoAboutADiskPutsItAtTheBoxCentreTwiceAsLarge) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = emptyBox(8);
  add(s, 2, 2, 0.5);  // a quarter along the box, which is 8 x 1
  ViewOptions view;
  view.zoom = 2, view.centerX = 2, view.centerY = 2;
  const FrameLayout a = r.layout(s), b = r.layout(s, withView(view));
  // Only the content zooms: the bands and the box stay where they are.
  expectSameRect(a.header, b.header);
  expectSameRect(a.box, b.box);
  expectSameRect(a.legend, b.legend);
  EXPECT_NEAR(b.toPixelX(2), b.box.x + 0.5 * b.box.w, 1e-3);
  EXPECT_NEAR(b.toPixelY(2), b.box.y + 0.5 * b.box.h, 1e-3);
  EXPECT_DOUBLE_EQ(b.pixelsPerUnit, 2 * a.pixelsPerUnit);

  // The same in the pixels: the disk's run along its centre row moves and doubles.
  const InkedRun before = inkedRun(r.render(s, "plain"), a, int(a.toPixelY(2)));
  const InkedRun after = inkedRun(r.render(s, "plain", withView(view)), b, int(b.toPixelY(2)));
  const double diameter = 2 * 0.5 * a.pixelsPerUnit;
  EXPECT_NEAR(before.length(), diameter, 2);
  EXPECT_NEAR(before.centre(), a.toPixelX(2), 1.5);
  EXPECT_GT(std::abs(before.centre() - (a.box.x + 0.5 * a.box.w)), diameter);
  EXPECT_NEAR(after.length(), 2 * diameter, 3);
  EXPECT_NEAR(after.centre(), b.box.x + 0.5 * b.box.w, 1.5);
}

TEST(RenderView, PixelToWorldToPixelRoundTripsUnderZoomAndPan) {
  Snapshot s = threeDisks();
  for (bool images : {false, true}) {
    ViewOptions view;
    view.zoom = 3.7, view.centerX = 1.3, view.centerY = 2.2, view.periodicImages = images;
    const FrameLayout l = layoutWith(s, view);
    const WorldPoint c = l.toWorld(l.box.x + 0.5f * l.box.w, l.box.y + 0.5f * l.box.h);
    EXPECT_NEAR(c.x, 1.3, 1e-4);
    EXPECT_NEAR(c.y, 2.2, 1e-4);
    for (float px : {0.0f, 17.5f, 200.25f, 399.0f})
      for (float py : {3.0f, 150.5f, 390.0f}) {
        const WorldPoint w = l.toWorld(px, py);
        EXPECT_NEAR(l.toPixelX(w.x), px, 1e-3);
        EXPECT_NEAR(l.toPixelY(w.y), py, 1e-3);
      }
    for (double x : {-2.0, 0.25, 3.0, 9.5}) EXPECT_NEAR(l.toWorldX(l.toPixelX(x)), x, 1e-4);
    for (double y : {0.5, 2.0, 3.3}) EXPECT_NEAR(l.toWorldY(l.toPixelY(y)), y, 1e-4);
  }
}

TEST(RenderView, PickDiskFindsTheDiskUnderItsCentrePixel) {
  Snapshot s = emptyBox(8);
  add(s, 2, 2, 0.5);
  add(s, 3, 2, 0.5);
  add(s, 5, 1.5, 0.4, 1);
  ViewOptions zoomed, images;
  zoomed.zoom = 2, zoomed.centerX = 3.5, zoomed.centerY = 1.8;  // shows [1.5, 5.5] x [1.45, 2.15]
  images.periodicImages = true;
  for (const ViewOptions& view : {ViewOptions{}, zoomed, images}) {
    const FrameLayout l = layoutWith(s, view);
    for (size_t i = 0; i < s.size(); ++i)
      EXPECT_EQ(pickDisk(s, l, l.toPixelX(s.x[i]), l.toPixelY(s.y[i])), int(i));
    EXPECT_EQ(pickDisk(s, l, l.toPixelX(4.0), l.toPixelY(2.0)), -1);  // between disks
    EXPECT_EQ(pickDisk(s, l, l.toPixelX(2.5), l.toPixelY(1.6)), -1);  // below the gap
    EXPECT_EQ(pickDisk(s, l, l.toPixelX(2), 2), -1);                  // in the header band
  }
  ViewOptions noWalls;
  noWalls.walls = false;
  const FrameLayout l = layoutWith(s, noWalls);
  EXPECT_EQ(pickDisk(s, l, l.toPixelX(5), l.toPixelY(1.5)), -1);  // hidden, not pickable
}

TEST(RenderView, PickDiskFindsADiskStraddlingTheSeamFromItsImageSide) {
  Snapshot s = emptyBox(8);
  add(s, 0.2, 2, 0.5);  // spans x in [-0.3, 0.7]: its image spans [7.7, 8.7]
  add(s, 4, 2, 0.5);
  const FrameLayout l = layoutWith(s, {});
  EXPECT_EQ(pickDisk(s, l, l.toPixelX(7.9), l.toPixelY(2.1)), 0);
  EXPECT_EQ(pickDisk(s, l, l.toPixelX(0.05), l.toPixelY(2.1)), 0);
  EXPECT_EQ(pickDisk(s, l, l.toPixelX(7.5), l.toPixelY(2.1)), -1);
  ViewOptions images;
  images.periodicImages = true;  // shows x in [-4, 12]
  const FrameLayout li = layoutWith(s, images);
  EXPECT_EQ(pickDisk(s, li, li.toPixelX(8.5), li.toPixelY(2.1)), 0);
  EXPECT_EQ(pickDisk(s, li, li.toPixelX(-0.25), li.toPixelY(2.1)), 0);
  EXPECT_EQ(pickDisk(s, li, li.toPixelX(11.8), li.toPixelY(2.1)), 1);  // disk 1 at 4 + Lx
  // Without images a view panned past Lx shows nothing there, so nothing is picked.
  ViewOptions panned;
  panned.zoom = 2, panned.centerX = 8;  // shows x in [6, 10]
  const FrameLayout lp = layoutWith(s, panned);
  EXPECT_EQ(pickDisk(s, lp, lp.toPixelX(7.9), lp.toPixelY(2.1)), 0);
  EXPECT_EQ(pickDisk(s, lp, lp.toPixelX(8.3), lp.toPixelY(2.1)), -1);
}

TEST(RenderView, WithoutImagesAPannedViewIsCutAtTheBoxEdge) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = emptyBox(8);
  add(s, 0.2, 2, 0.5);
  add(s, 4, 2, 0.5);
  ViewOptions view;
  view.zoom = 2, view.centerX = 8;  // shows x in [6, 10], y in [1.75, 2.25]
  RgbaImage image = r.render(s, "plain", withView(view));
  FrameLayout l = r.layout(s, withView(view));
  EXPECT_COLOR(pixelAt(image, l, 7.9, 2.2), palette::kPlain);
  EXPECT_COLOR(pixelAt(image, l, 8.1, 2.2), kWhite);  // the seam image past Lx is scissored
  view.periodicImages = true;
  image = r.render(s, "plain", withView(view));
  l = r.layout(s, withView(view));
  EXPECT_COLOR(pixelAt(image, l, 8.1, 2.2), palette::kPlain);
}

TEST(RenderView, PeriodicImagesShowADiskNearZeroAlsoAtXPlusLx) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = emptyBox(8);
  add(s, 1, 2, 0.5);    // not on the seam: no image without the option
  add(s, 6.5, 2, 0.5);  // its image left of the box at -1.5
  ViewOptions view;
  view.periodicImages = true;
  const FrameLayout l = r.layout(s, withView(view));
  EXPECT_DOUBLE_EQ(l.world.xMin, -4);
  EXPECT_DOUBLE_EQ(l.world.xMax, 12);
  const PixelRect cell = l.cellPixels();  // the outline: the middle half of the box
  EXPECT_NEAR(cell.x, l.box.x + 0.25 * l.box.w, 1e-3);
  EXPECT_NEAR(cell.w, 0.5 * l.box.w, 1e-3);
  const RgbaImage image = r.render(s, "plain", withView(view));
  EXPECT_COLOR(pixelAt(image, l, 1, 2.25), palette::kPlain);
  EXPECT_COLOR(pixelAt(image, l, 9, 2.25), palette::kPlain);
  EXPECT_COLOR(pixelAt(image, l, -1.5, 2.25), palette::kPlain);
  EXPECT_COLOR(pixelAt(image, l, 3, 2.25), kWhite);
  EXPECT_COLOR(pixelAt(image, l, 10.5, 2.25), kWhite);
  // The outline still marks x = 0: ink in the columns around it, on a row clear of disks.
  const int row = int(l.toPixelY(1.6)), col = int(std::floor(cell.x));
  int ink = 0;
  for (int x = col - 2; x <= col + 1; ++x)
    ink = std::max(ink, colorDistance(image.at(x, row), kWhite));
  EXPECT_GT(ink, 30);
}

TEST(RenderView, WallsOffLeavesNoWallColouredPixels) {
  OffscreenRenderer r(kSize, kSize);
  const Snapshot s = threeDisks();
  ViewOptions view;
  view.walls = false;
  // "plain": free disks are blue, so only walls are grey (the contacts mode's grey rims are).
  const FrameLayout l = r.layout(s);
  EXPECT_GT(countInBox(r.render(s, "plain"), l, palette::kWall), 100u);
  const RgbaImage image = r.render(s, "plain", withView(view));
  EXPECT_EQ(countInBox(image, l, palette::kWall), 0u);
  EXPECT_COLOR(pixelAt(image, l, 2.0, 2.25), palette::kPlain);
  // The rolling contact 1-2 ends on the wall grain, so it goes too; the sliding one stays.
  const RgbaImage contacts = r.render(s, "contacts", withView(view));
  EXPECT_EQ(countInBox(contacts, l, palette::kRolling), 0u);
  EXPECT_GT(countInBox(contacts, l, palette::kSliding), 10u);
}

TEST(RenderView, ContactsOffLeavesNoContactColouredPixels) {
  OffscreenRenderer r(kSize, kSize);
  const Snapshot s = threeDisks();
  const FrameLayout l = r.layout(s);
  const RgbaImage on = r.render(s, "contacts");
  EXPECT_GT(countInBox(on, l, palette::kSliding), 10u);
  EXPECT_GT(countInBox(on, l, palette::kRolling), 10u);
  ViewOptions view;
  view.contacts = false;
  const RgbaImage off = r.render(s, "contacts", withView(view));
  EXPECT_EQ(countInBox(off, l, palette::kSliding), 0u);
  EXPECT_EQ(countInBox(off, l, palette::kRolling), 0u);
  EXPECT_COLOR(pixelAt(off, l, 2.0, 2.25), palette::kNeutral);
  EXPECT_COLOR(pixelAt(off, l, 2.75, 1.0), palette::kWall);
}

TEST(RenderView, RotationMarksOffChangesTheRotatedDisk) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = emptyBox(4);
  add(s, 2, 2, 0.5);
  const double theta = 1.0, R = 0.5;
  s.theta[0] = theta;
  ViewOptions view;
  view.rotationMarks = false;
  const FrameLayout l = r.layout(s);
  const RgbaImage on = r.render(s, "plain"), off = r.render(s, "plain", withView(view));
  const double tx = 2 + 0.6 * R * std::cos(theta), ty = 2 + 0.6 * R * std::sin(theta);
  EXPECT_GT(colorDistance(pixelAt(on, l, tx, ty), palette::kPlain), 40);  // the tick along theta
  EXPECT_COLOR(pixelAt(off, l, tx, ty), palette::kPlain);
  // Across theta there is no tick either way.
  const double ax = 2 - 0.6 * R * std::sin(theta), ay = 2 + 0.6 * R * std::cos(theta);
  EXPECT_COLOR(pixelAt(on, l, ax, ay), palette::kPlain);
  EXPECT_COLOR(pixelAt(off, l, ax, ay), palette::kPlain);
  size_t changed = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) changed += colorDistance(on.at(x, y), off.at(x, y)) > 40;
  EXPECT_GT(changed, 50u);
}

}  // namespace
}  // namespace shearlab::testing
