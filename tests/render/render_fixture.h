// Off-screen rendering for the tests: an OSMesa context and a renderer of one size, and the
// pixel that shows a given point of the box.
#pragma once
#include <string>

#include "render/image.h"
#include "render/offscreen_context.h"
#include "render/renderer.h"

namespace shearlab::testing {

class OffscreenRenderer {
 public:
  // `fontPath`: the text font (render/fonts.h); a missing file gives the ASCII fallback.
  OffscreenRenderer(int width, int height, const std::string& fontPath = shearlabFontPath());
  Glyphs glyphs() const { return renderer_.glyphs(); }
  RgbaImage render(const Snapshot& snap, const std::string& mode, RenderOptions options = {});
  FrameLayout layout(const Snapshot& snap, const RenderOptions& options = {}) const;

 private:
  OffscreenContext context_;  // first: current before the renderer makes GL objects
  Renderer renderer_;
};

// The colour of the pixel showing world point (x, y).
Rgba pixelAt(const RgbaImage& image, const FrameLayout& layout, double x, double y);
// Largest difference of the r, g, b channels.
int colorDistance(Rgba a, Rgba b);

// A sheared box Lx wide with no grains, and a grain added to it (theta 0, affine velocity).
Snapshot emptyBox(double Lx);
void add(Snapshot& s, double x, double y, double R, uint8_t kind = 0);
// Free disks 0 (2, 2) and 1 (3, 2) and wall grain 2 (3, 1); 0-1 slides, 1-2 rolls.
Snapshot threeDisks();

constexpr int kTolerance = 3;  // flat fills come out exact; allow rounding
#define EXPECT_COLOR(actual, expected)                                                 \
  EXPECT_LE(colorDistance(actual, expected), kTolerance)                               \
      << "got " << int((actual).r) << "," << int((actual).g) << "," << int((actual).b) \
      << " expected " << int((expected).r) << "," << int((expected).g) << "," << int((expected).b)

}  // namespace shearlab::testing
