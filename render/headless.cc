// headless.h with OSMesa: an OffscreenContext + Renderer per painter.
#include "headless.h"

#include <filesystem>

#include "color_mode_registry.h"
#include "offscreen_context.h"
#include "png_io.h"
#include "read_pixels.h"
#include "renderer.h"

namespace shearlab {
namespace {

constexpr int kPngLevel = 1;  // encoding is the bottleneck: see docs/rendering.md

class OffscreenPainter : public FramePainter {
 public:
  explicit OffscreenPainter(const FrameSettings& s)
      : context_(s.width, s.height), mode_(makeColorMode(s.color)) {
    if (!mode_) throw std::invalid_argument("unknown colour mode '" + s.color + "'");
    options_.mode.arrows = s.arrows;
    options_.mode.range = s.range;
  }
  RgbaImage paint(const Snapshot& snap) override {
    context_.makeCurrent();
    renderer_.draw(snap, *mode_, options_, {0, 0, context_.width(), context_.height()});
    return readPixels(0, 0, context_.width(), context_.height());
  }

 private:
  OffscreenContext context_;  // first: made current before the renderer's GL objects
  Renderer renderer_;
  std::unique_ptr<ColorMode> mode_;
  RenderOptions options_;
};

void requireValid(const FrameSettings& s) {
  const std::string problem = checkFrameSettings(s);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

}  // namespace

std::string framesUnavailableReason() {
  return "";
}

std::string checkFrameSettings(const FrameSettings& s) {
  if (!makeColorMode(s.color)) {
    std::string names;
    for (const auto& n : colorModeNames()) names += (names.empty() ? "" : ", ") + n;
    return "unknown colour mode '" + s.color + "' (known: " + names + ")";
  }
  if (s.width < kMinFrameSide || s.height < kMinFrameSide || s.width > kMaxFrameSide ||
      s.height > kMaxFrameSide)
    return "frame size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
           " is outside " + std::to_string(kMinFrameSide) + ".." + std::to_string(kMaxFrameSide);
  if (!(s.range >= 0)) return "the colour range must be positive (0 = automatic)";
  return "";
}

std::string frameColorModes() {
  return colorModeHelp();
}

void renderSnapshotToPng(const Snapshot& snap, const std::string& pngPath,
                         const FrameSettings& settings) {
  requireValid(settings);
  OffscreenPainter painter(settings);
  writePng(pngPath, painter.paint(snap), kPngLevel);
}

std::unique_ptr<FrameRecorder> makePngFrameRecorder(const std::string& framesDir,
                                                    const FrameSettings& settings,
                                                    FrameRecorderOptions options) {
  requireValid(settings);
  std::error_code ec;
  std::filesystem::create_directories(framesDir, ec);
  if (ec) throw std::runtime_error("cannot create '" + framesDir + "': " + ec.message());
  return std::make_unique<FrameRecorder>(
      [settings] { return std::make_unique<OffscreenPainter>(settings); },
      [framesDir](int64_t index, const RgbaImage& image) {
        writePng(framePath(framesDir, index), image, kPngLevel);
      },
      std::move(options));
}

}  // namespace shearlab
