// FrameRecorder: every submitted frame is written, in order, and a slow sink makes submit()
// wait instead of dropping frames.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

#include "render/headless.h"
#include "render/mode_support.h"
#include "render/png_io.h"
#include "render/renderer.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "shearlab_render_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// One disk whose x position encodes the frame number.
std::shared_ptr<const Snapshot> numberedSnapshot(int k) {
  auto s = std::make_shared<Snapshot>();
  s->scene = "recorder";
  s->Lx = 10, s->yBottom = 0, s->yTop = 2, s->strain = k;
  s->x = {1.0 + k}, s->y = {1}, s->R = {0.5}, s->vx = {0}, s->vy = {0}, s->w = {0};
  s->theta = {0}, s->kind = {0};
  return s;
}

// Paints a tiny image whose first pixel is the snapshot's strain (its frame number).
class NumberPainter : public FramePainter {
 public:
  RgbaImage paint(const Snapshot& s) override {
    RgbaImage image(2, 2);
    image.set(0, 0, {uint8_t(s.strain), 0, 0, 255});
    return image;
  }
};

TEST(FrameRecorder, WritesEverySubmittedFrameAsAPngInOrder) {
  const fs::path dir = freshDir("pngs");
  FrameSettings settings;
  settings.width = settings.height = 128;
  settings.color = "plain";
  constexpr int kFrames = 5;
  auto recorder = makePngFrameRecorder(dir.string(), settings);
  for (int k = 0; k < kFrames; ++k) EXPECT_EQ(recorder->submit(numberedSnapshot(k)), k);
  recorder->finish();
  EXPECT_EQ(recorder->written(), kFrames);

  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++files, (void)e;
  EXPECT_EQ(files, size_t(kFrames)) << "stray files in " << dir;
  for (int k = 0; k < kFrames; ++k) {
    const RgbaImage image = readPng(framePath(dir.string(), k));
    ASSERT_EQ(image.width, 128);
    ASSERT_EQ(image.height, 128);
    std::set<uint32_t> colors;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) colors.insert(image.at(x, y).packed());
    EXPECT_GT(colors.size(), 2u) << "frame " << k << " is flat";
    // Frame k shows snapshot k: its disk sits at x = 1 + k.
    const auto snap = numberedSnapshot(k);
    const FrameLayout l = Renderer::layoutFor(*snap, {}, {0, 0, 128, 128});
    EXPECT_EQ(image.at(int(l.toPixelX(snap->x[0])), int(l.toPixelY(snap->y[0]))), palette::kPlain)
        << "frame " << k;
  }
  EXPECT_EQ(nextFrameIndex(dir.string()), kFrames);
}

TEST(FrameRecorder, SlowSinkMakesSubmitWaitAndNothingIsDropped) {
  std::mutex m;
  std::vector<int64_t> order;
  std::vector<int> painted;
  auto slowSink = [&](int64_t index, const RgbaImage& image) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lock(m);
    order.push_back(index);
    painted.push_back(image.at(0, 0).r);
  };
  int warnings = 0;
  FrameRecorderOptions options;
  options.queueCapacity = 1;
  options.writerThreads = 1;
  options.firstIndex = 10;
  options.onFirstWait = [&] { ++warnings; };
  FrameRecorder recorder([] { return std::make_unique<NumberPainter>(); }, slowSink, options);
  constexpr int kFrames = 8;
  for (int k = 0; k < kFrames; ++k) recorder.submit(numberedSnapshot(k));
  recorder.finish();
  EXPECT_TRUE(recorder.waited());
  EXPECT_EQ(warnings, 1) << "the wait is reported exactly once";
  ASSERT_EQ(order.size(), size_t(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(order[k], 10 + k);
    EXPECT_EQ(painted[k], k);
  }
}

TEST(FrameRecorder, PainterFailureSurfacesAtConstruction) {
  auto failing = []() -> std::unique_ptr<FramePainter> { throw std::runtime_error("no GL here"); };
  try {
    FrameRecorder recorder(failing, [](int64_t, const RgbaImage&) {});
    FAIL() << "constructor did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "no GL here");
  }
}

TEST(FrameRecorder, SinkFailureSurfacesAtSubmitOrFinish) {
  auto sink = [](int64_t index, const RgbaImage&) {
    if (index == 1) throw std::runtime_error("disk full");
  };
  FrameRecorder recorder([] { return std::make_unique<NumberPainter>(); }, sink);
  EXPECT_THROW(
      {
        for (int k = 0; k < 50; ++k) {
          recorder.submit(numberedSnapshot(k % 200));
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        recorder.finish();
      },
      std::runtime_error);
  EXPECT_THROW(recorder.finish(), std::runtime_error);
}

int threadNiceness() {
  return getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
}

// Paints like NumberPainter and notes the render thread's priority.
class PriorityNotingPainter : public NumberPainter {
 public:
  explicit PriorityNotingPainter(std::atomic<int>* nice) : nice_(nice) {}
  RgbaImage paint(const Snapshot& s) override {
    *nice_ = threadNiceness();
    return NumberPainter::paint(s);
  }

 private:
  std::atomic<int>* nice_;
};

// In the background the frame threads yield to the stepping thread (a higher nice value);
// the submitting thread keeps its own priority; without the option nothing changes.
TEST(FrameRecorder, BackgroundFrameThreadsRunBelowTheSubmittersPriority) {
  const int own = threadNiceness();
  if (own >= 19) GTEST_SKIP() << "already at the lowest priority";
  for (const bool background : {true, false}) {
    std::atomic<int> painterNice{-100}, sinkNice{-100};
    FrameRecorderOptions options;
    options.background = background;
    options.writerThreads = 1;
    FrameRecorder recorder([&] { return std::make_unique<PriorityNotingPainter>(&painterNice); },
                           [&](int64_t, const RgbaImage&) { sinkNice = threadNiceness(); },
                           options);
    recorder.submit(numberedSnapshot(0));
    recorder.finish();
    EXPECT_EQ(threadNiceness(), own);
    if (background) {
      EXPECT_GT(painterNice.load(), own);
      EXPECT_GT(sinkNice.load(), own);
    } else {
      EXPECT_EQ(painterNice.load(), own);
      EXPECT_EQ(sinkNice.load(), own);
    }
  }
}

TEST(FrameRecorder, BadSettingsAreRejectedBeforeAnyThreadStarts) {
  FrameSettings s;
  s.color = "sparkles";
  EXPECT_THROW(makePngFrameRecorder(freshDir("bad").string(), s), std::invalid_argument);
}

}  // namespace
}  // namespace shearlab
