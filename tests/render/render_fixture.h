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
  OffscreenRenderer(int width, int height);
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

}  // namespace shearlab::testing
