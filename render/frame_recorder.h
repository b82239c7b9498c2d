// Frames from a running simulation without stalling it more than the disk forces: submit()
// hands a snapshot to a render thread (which owns the GL context) and returns; finished images
// go to writer threads (PNG encoding is the slow part) through bounded queues. When the queues
// are full, submit() waits instead of dropping a frame, and says so once (onFirstWait).
//
// GL-free: the painter (a GL context + renderer, or a fake in tests) and the sink (PNG files,
// or a fake) are injected. makePngFrameRecorder() in headless.h wires the real ones.
#pragma once
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/run/snapshot.h"
#include "image.h"

namespace shearlab {

// Turns snapshots into images. Created, used and destroyed on the render thread only.
class FramePainter {
 public:
  virtual ~FramePainter() = default;
  virtual RgbaImage paint(const Snapshot& snap) = 0;
};

// Stores frame `index`; called on writer threads, possibly several at once, in any order.
using FrameSink = std::function<void(int64_t index, const RgbaImage& image)>;

struct FrameRecorderOptions {
  size_t queueCapacity = 4;  // snapshots waiting to be painted, and images waiting to be written
  int writerThreads = 2;
  int64_t firstIndex = 0;  // index of the first submitted frame (resumed runs continue)
  // The render and writer threads (and the rasteriser threads the GL driver starts from the
  // render thread) run at a lower priority, so a stepping thread sharing their cores keeps
  // its pace: frames then cost the run only the cores it leaves idle.
  bool background = false;
  // Called once, on the submitting thread, the first time submit() has to wait.
  std::function<void()> onFirstWait;
};

class FrameRecorder {
 public:
  using PainterFactory = std::function<std::unique_ptr<FramePainter>()>;

  // Starts the threads. `makePainter` runs on the render thread before this returns, so an
  // error there (no GL, bad colour mode) is thrown here and not at the first frame.
  FrameRecorder(PainterFactory makePainter, FrameSink sink, FrameRecorderOptions options = {});
  // Finishes the queued frames; errors are lost here, call finish() to see them.
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  // Queues one frame and returns its index. Waits while the queues are full; never drops.
  // Throws the first error of a previous frame (std::runtime_error from painter or sink).
  int64_t submit(std::shared_ptr<const Snapshot> snap);
  // Waits until every submitted frame is stored, stops the threads, rethrows the first error.
  // Further submit() calls throw. Idempotent.
  void finish();

  int64_t submitted() const { return nextIndex_ - options_.firstIndex; }
  int64_t written() const { return written_.load(); }
  bool waited() const { return waited_.load(); }  // submit() had to wait at least once

 private:
  struct Queues;
  void renderLoop(PainterFactory makePainter, std::promise<void>* started);
  void writeLoop();
  void fail(std::exception_ptr error);
  void rethrowIfFailed();

  FrameRecorderOptions options_;
  FrameSink sink_;
  std::unique_ptr<Queues> queues_;
  std::thread renderer_;
  std::vector<std::thread> writers_;
  int64_t nextIndex_;
  std::atomic<int64_t> written_{0};
  std::atomic<bool> waited_{false}, failed_{false};
  bool finished_ = false;
  std::mutex errorMutex_;
  std::exception_ptr error_;
};

}  // namespace shearlab
