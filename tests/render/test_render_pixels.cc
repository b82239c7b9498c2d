// Pixels of hand-built snapshots rendered off-screen: disk colours, contact colours, the legend,
// and the periodic images at the x seam.
#include <gtest/gtest.h>

#include <cmath>

#include "render/color_mode_registry.h"
#include "render/colormaps.h"
#include "render/gl_api.h"
#include "render/mode_support.h"
#include "render/read_pixels.h"
#include "render_fixture.h"

namespace shearlab::testing {
namespace {

constexpr int kSize = 400;

TEST(RenderPixels, ContactsModeShowsSlidingAndRollingInTheirColours) {
  OffscreenRenderer r(kSize, kSize);
  const Snapshot s = threeDisks();
  const RgbaImage image = r.render(s, "contacts");
  const FrameLayout l = r.layout(s);
  EXPECT_COLOR(pixelAt(image, l, 2.5, 2.0), palette::kSliding);
  EXPECT_COLOR(pixelAt(image, l, 3.0, 1.5), palette::kRolling);
  // Inside each disk, away from the contact lines and the rotation tick.
  EXPECT_COLOR(pixelAt(image, l, 2.0, 2.25), palette::kNeutral);
  EXPECT_COLOR(pixelAt(image, l, 3.0, 2.25), palette::kNeutral);
  EXPECT_COLOR(pixelAt(image, l, 2.75, 1.0), palette::kWall);
  // Background between the disks.
  EXPECT_COLOR(pixelAt(image, l, 4.5, 3.0), Rgba::hex(0xffffff));
}

// Three mutually touching disks; rolling contacts lock them, one sliding contact does not.
Snapshot triangle(bool oneSliding) {
  Snapshot s = emptyBox(6);
  s.mu_p = 0.5;
  add(s, 2, 2, 0.5);
  add(s, 3, 2, 0.5);
  add(s, 2.5, 2 + std::sqrt(0.75), 0.5);
  s.contacts.push_back({0, 1, 1.0, 0, 1, 0, false});
  s.contacts.push_back({1, 2, 1.0, 0, -0.5, 0.87, oneSliding});
  s.contacts.push_back({0, 2, 1.0, 0, 0.5, 0.87, false});
  return s;
}

TEST(RenderPixels, RigidityColoursARigidTriangleAndNotAFloppyOne) {
  OffscreenRenderer r(kSize, kSize);
  const Snapshot rigid = triangle(false), floppy = triangle(true);
  const RgbaImage a = r.render(rigid, "rigidity"), b = r.render(floppy, "rigidity");
  const FrameLayout la = r.layout(rigid), lb = r.layout(floppy);
  // Inside disk 0, away from contact lines and the rotation tick.
  EXPECT_COLOR(pixelAt(b, lb, 1.8, 1.85), palette::kNeutral);
  EXPECT_GT(colorDistance(pixelAt(a, la, 1.8, 1.85), palette::kNeutral), 60);
  EXPECT_COLOR(pixelAt(a, la, 1.8, 1.85), pixelAt(a, la, 2.5, 2.95));  // one colour per cluster
  // The slip line between disks 1 and 2 is drawn only in the floppy one.
  EXPECT_COLOR(pixelAt(b, lb, 2.75, 2 + std::sqrt(0.75) / 2), palette::kSliding);
  EXPECT_GT(colorDistance(pixelAt(a, la, 2.75, 2 + std::sqrt(0.75) / 2), palette::kSliding), 60);
}

TEST(RenderPixels, DiskCentresCarryTheModeColour) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = threeDisks();
  s.vx[1] += 2 * s.gammaDot;  // |V - V^a| = 2 gamma_dot D: the top of a bar with range 2
  RenderOptions o;
  o.mode.range = 2;
  const RgbaImage image = r.render(s, "nonaffine", o);
  const FrameLayout l = r.layout(s, o);
  EXPECT_COLOR(pixelAt(image, l, 2, 2), sampleColormap(Colormap::Viridis, 0));
  EXPECT_COLOR(pixelAt(image, l, 3, 2), sampleColormap(Colormap::Viridis, 1));
  EXPECT_COLOR(pixelAt(image, l, 3, 1), palette::kWall);
}

TEST(RenderPixels, LegendAndHeaderAreDrawn) {
  OffscreenRenderer r(kSize, kSize);
  const Snapshot s = threeDisks();
  const RgbaImage image = r.render(s, "contacts");
  const FrameLayout l = r.layout(s);
  size_t inked = 0, sliding = 0, rolling = 0, area = 0;
  for (int y = int(l.legend.y); y < int(l.legend.y + l.legend.h); ++y)
    for (int x = int(l.legend.x); x < int(l.legend.x + l.legend.w); ++x, ++area) {
      const Rgba c = image.at(x, y);
      inked += colorDistance(c, Rgba::hex(0xffffff)) > 40;
      sliding += colorDistance(c, palette::kSliding) <= kTolerance;
      rolling += colorDistance(c, palette::kRolling) <= kTolerance;
    }
  EXPECT_GT(inked, area / 100) << "legend band is (nearly) empty";
  EXPECT_GT(sliding, 10u) << "no sliding swatch in the legend";
  EXPECT_GT(rolling, 10u) << "no rolling swatch in the legend";
  size_t header = 0;
  for (int y = 0; y < int(l.header.h); ++y)
    for (int x = 0; x < image.width; ++x) header += image.at(x, y).r < 100;
  EXPECT_GT(header, 50u) << "no text in the header";
}

TEST(RenderPixels, ColourBarRunsThroughTheColourMap) {
  OffscreenRenderer r(kSize, kSize);
  const Snapshot s = threeDisks();
  const RgbaImage image = r.render(s, "nonaffine");
  const FrameLayout l = r.layout(s);
  // Both ends of viridis appear in the legend band.
  bool low = false, high = false;
  for (int y = int(l.legend.y); y < int(l.legend.y + l.legend.h); ++y)
    for (int x = 0; x < image.width; ++x) {
      low |= colorDistance(image.at(x, y), sampleColormap(Colormap::Viridis, 0.02)) <= 6;
      high |= colorDistance(image.at(x, y), sampleColormap(Colormap::Viridis, 0.98)) <= 6;
    }
  EXPECT_TRUE(low);
  EXPECT_TRUE(high);
}

TEST(RenderPixels, DiskStraddlingTheSeamAppearsOnBothEdges) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = emptyBox(8);
  add(s, 0.2, 2, 0.5);  // spans x in [-0.3, 0.7]: its image spans [7.7, 8.7]
  add(s, 4, 2, 0.5);
  const RgbaImage image = r.render(s, "plain");
  const FrameLayout l = r.layout(s);
  EXPECT_COLOR(pixelAt(image, l, 0.05, 2.2), palette::kPlain);
  EXPECT_COLOR(pixelAt(image, l, 7.9, 2.2), palette::kPlain);
  EXPECT_COLOR(pixelAt(image, l, 7.5, 2.2), Rgba::hex(0xffffff));  // left of the image
}

TEST(RenderPixels, ContactAcrossTheSeamUsesTheMinimumImage) {
  OffscreenRenderer r(kSize, kSize);
  Snapshot s = emptyBox(8);
  add(s, 0.3, 2, 0.4);
  add(s, 7.6, 2, 0.4);  // 0.7 apart through the seam, 7.3 apart across the box
  s.contacts.push_back({0, 1, 1.0, 0.0, -1, 0, false});
  const RgbaImage image = r.render(s, "contacts");
  const FrameLayout l = r.layout(s);
  EXPECT_COLOR(pixelAt(image, l, 0.02, 2), palette::kRolling);
  EXPECT_COLOR(pixelAt(image, l, 7.98, 2), palette::kRolling);
  EXPECT_COLOR(pixelAt(image, l, 4.0, 2), Rgba::hex(0xffffff));  // not drawn across the box
}

TEST(RenderPixels, DrawsOnlyInsideItsViewport) {
  // A window with two views side by side: the renderer must leave the left half alone.
  OffscreenContext context(2 * kSize, kSize);
  Renderer renderer;
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  const Snapshot s = threeDisks();
  const Viewport right{kSize, 0, kSize, kSize, 2 * kSize, kSize};
  renderer.draw(s, *makeColorMode("plain"), {}, right);
  const RgbaImage image = readPixels(0, 0, 2 * kSize, kSize);
  size_t touched = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) touched += !(image.at(x, y) == Rgba::hex(0x000000));
  EXPECT_EQ(touched, 0u) << "pixels drawn outside the viewport";
  const FrameLayout l = Renderer::layoutFor(s, {}, right);
  const int col = kSize + int(l.toPixelX(2.0)), row = int(l.toPixelY(2.25));
  EXPECT_COLOR(image.at(col, row), palette::kPlain);
  EXPECT_COLOR(image.at(kSize + 5, kSize / 2), Rgba::hex(0xffffff));  // its own background
}

}  // namespace
}  // namespace shearlab::testing
