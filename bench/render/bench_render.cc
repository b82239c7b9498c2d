// Frames per second of the headless renderer at 1024x1024 (counter "fps"), colour mode
// "contacts" (disks + every contact), synthetic sheared states of 2,000 and 20,000 disks;
// "fps" is frames per second of wall-clock time (llvmpipe rasterises on its own threads):
//   Draw         one frame drawn and finished (glFinish)
//   DrawPlain    the same in colour mode "plain": disks only, no contacts
//   DrawReadback the same plus glReadPixels into memory (what every PNG frame needs)
//   RecorderPng  through FrameRecorder: the render thread plus 2 PNG writer threads (zlib
//                level 1); 16 frames submitted and all written, wall time: what `run --frames`
//                costs when the engine submits faster than frames can be stored
//   PngEncode    one 1024x1024 frame encoded and written on one core (what writePng does)
//   PngFilters   libpng level 1 with no row filter (0, what writePng uses) vs libpng's
//                adaptive choice of all five (1): time and bytes of the same frame
// Run: BUILD/bench/render/shearlab_render_bench   (numbers in docs/rendering.md)
#include <benchmark/benchmark.h>
#include <png.h>

#include <cstdio>

#include <chrono>
#include <filesystem>

#include "render/color_mode_registry.h"
#include "render/gl_api.h"
#include "render/headless.h"
#include "render/offscreen_context.h"
#include "render/png_io.h"
#include "render/read_pixels.h"
#include "render/renderer.h"
#include "synthetic_snapshot.h"

namespace shearlab::bench {
namespace {

constexpr int kSide = 1024;
constexpr int kRecorderFrames = 16;
namespace fs = std::filesystem;

std::shared_ptr<const Snapshot> snapshotOf(int64_t n) {
  static const auto small = std::make_shared<const Snapshot>(syntheticSnapshot(2000));
  static const auto large = std::make_shared<const Snapshot>(syntheticSnapshot(20000));
  return n <= 2000 ? small : large;
}

void report(benchmark::State& state, double frames) {
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["contacts"] = double(snapshotOf(state.range(0))->contacts.size());
}

fs::path scratchFolder() {
  const fs::path dir = fs::temp_directory_path() / "shearlab_render_bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void drawFrames(benchmark::State& state, const char* modeName) {
  const auto snap = snapshotOf(state.range(0));
  OffscreenContext context(kSide, kSide);
  Renderer renderer;
  const auto mode = makeColorMode(modeName);
  for (auto _ : state) {
    renderer.draw(*snap, *mode, {}, {0, 0, kSide, kSide});
    glFinish();
  }
  report(state, double(state.iterations()));
}

void Draw(benchmark::State& state) {
  drawFrames(state, "contacts");
}
void DrawPlain(benchmark::State& state) {
  drawFrames(state, "plain");
}

void DrawReadback(benchmark::State& state) {
  const auto snap = snapshotOf(state.range(0));
  OffscreenContext context(kSide, kSide);
  Renderer renderer;
  const auto mode = makeColorMode("contacts");
  for (auto _ : state) {
    renderer.draw(*snap, *mode, {}, {0, 0, kSide, kSide});
    benchmark::DoNotOptimize(readPixels(0, 0, kSide, kSide));
  }
  report(state, double(state.iterations()));
}

void RecorderPng(benchmark::State& state) {
  const auto snap = snapshotOf(state.range(0));
  const fs::path dir = scratchFolder();
  FrameSettings settings;
  settings.width = settings.height = kSide;
  for (auto _ : state) {
    auto recorder = makePngFrameRecorder(dir.string(), settings);  // not timed: GL setup
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kRecorderFrames; ++k) recorder->submit(snap);
    recorder->finish();
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  report(state, double(state.iterations()) * kRecorderFrames);
  fs::remove_all(dir);
}

RgbaImage frameOf(int64_t n) {
  OffscreenContext context(kSide, kSide);
  Renderer renderer;
  renderer.draw(*snapshotOf(n), *makeColorMode("contacts"), {}, {0, 0, kSide, kSide});
  return readPixels(0, 0, kSide, kSide);
}

void PngEncode(benchmark::State& state) {
  const RgbaImage image = frameOf(state.range(0));
  const fs::path dir = scratchFolder();
  for (auto _ : state) writePng((dir / "frame.png").string(), image, 1);
  report(state, double(state.iterations()));
  state.counters["bytes"] = double(fs::file_size(dir / "frame.png"));
  fs::remove_all(dir);
}

// Bare libpng so the filter is the only difference.
size_t encodeWithFilters(const RgbaImage& image, const std::string& path, int filters) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, filters);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_bytep> rows(size_t(image.height));
  for (int r = 0; r < image.height; ++r)
    rows[r] = const_cast<png_bytep>(&image.pixels[size_t(r) * image.width * 4]);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  const size_t bytes = size_t(std::ftell(f));
  std::fclose(f);
  return bytes;
}

void PngFilters(benchmark::State& state) {
  const RgbaImage image = frameOf(20000);
  const int filters = state.range(0) == 0 ? PNG_FILTER_NONE : PNG_ALL_FILTERS;
  const fs::path dir = scratchFolder();
  size_t bytes = 0;
  for (auto _ : state) bytes = encodeWithFilters(image, (dir / "frame.png").string(), filters);
  state.counters["fps"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes"] = double(bytes);
  fs::remove_all(dir);
}

BENCHMARK(Draw)->Arg(2000)->Arg(20000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(DrawPlain)->Arg(2000)->Arg(20000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(DrawReadback)->Arg(2000)->Arg(20000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(RecorderPng)
    ->Arg(2000)
    ->Arg(20000)
    ->UseManualTime()
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(PngEncode)->Arg(2000)->Arg(20000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(PngFilters)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shearlab::bench

int main(int argc, char** argv) {
  {
    shearlab::OffscreenContext probe(16, 16);
    benchmark::AddCustomContext("gl", probe.description());
    benchmark::AddCustomContext("frame", "1024x1024, colour mode contacts");
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
