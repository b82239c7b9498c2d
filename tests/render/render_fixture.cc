#include "render_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "render/color_mode_registry.h"
#include "render/read_pixels.h"

namespace shearlab::testing {

OffscreenRenderer::OffscreenRenderer(int width, int height, const std::string& fontPath)
    : context_(width, height), renderer_(fontPath) {}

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

Snapshot emptyBox(double Lx) {
  Snapshot s;
  s.scene = "pixels";
  s.phase = Phase::Shear;
  s.Lx = Lx;
  s.gammaDot = 0.01;
  s.yBottom = 0;
  s.yTop = 4;
  return s;
}

void add(Snapshot& s, double x, double y, double R, uint8_t kind) {
  s.x.push_back(x), s.y.push_back(y), s.R.push_back(R), s.kind.push_back(kind);
  s.vx.push_back(s.gammaDot * (y - s.yBottom)), s.vy.push_back(0);
  s.w.push_back(-s.gammaDot / 2), s.theta.push_back(0);
}

Snapshot threeDisks() {
  Snapshot s = emptyBox(6);
  add(s, 2, 2, 0.5);
  add(s, 3, 2, 0.5);
  add(s, 3, 1, 0.5, 1);
  s.contacts.push_back({0, 1, 1.0, 0.5, 1, 0, true});
  s.contacts.push_back({1, 2, 1.0, 0.1, 0, -1, false});
  return s;
}

}  // namespace shearlab::testing
