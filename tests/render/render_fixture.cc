#include "render_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "render/color_mode_registry.h"
#include "render/read_pixels.h"

namespace shearlab::testing {

OffscreenRenderer::OffscreenRenderer(int width, int height) : context_(width, height) {}

RgbaImage OffscreenRenderer::render(const Snapshot& snap, const std::string& mode,
                                    RenderOptions options) {
  const auto colorMode = makeColorMode(mode);
  if (!colorMode) throw std::invalid_argument("no colour mode " + mode);
  context_.makeCurrent();
  renderer_.draw(snap, *colorMode, options, {0, 0, context_.width(), context_.height()});
  return readPixels(0, 0, context_.width(), context_.height());
}

FrameLayout OffscreenRenderer::layout(const Snapshot& snap, const RenderOptions& options) const {
  return Renderer::layoutFor(snap, options, {0, 0, context_.width(), context_.height()});
}

Rgba pixelAt(const RgbaImage& image, const FrameLayout& layout, double x, double y) {
  const int col = std::clamp(int(std::floor(layout.toPixelX(x))), 0, image.width - 1);
  const int row = std::clamp(int(std::floor(layout.toPixelY(y))), 0, image.height - 1);
  return image.at(col, row);
}

int colorDistance(Rgba a, Rgba b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

}  // namespace shearlab::testing
