#include "frame_recorder.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <future>
#include <stdexcept>
#include <utility>

#include "bounded_queue.h"

namespace shearlab {
namespace {

// On Linux a nice value set with the thread's id applies to that thread alone, and threads it
// starts later inherit it. Best effort: a refusal leaves the normal priority.
void lowerThisThreadsPriority() {
  constexpr int kNicer = 10;  // CFS weight 1/10 of the stepping thread's on a shared core
  const auto self = static_cast<id_t>(gettid());
  setpriority(PRIO_PROCESS, self, std::min(19, getpriority(PRIO_PROCESS, self) + kNicer));
}

}  // namespace

struct FrameRecorder::Queues {
  struct Painted {
    int64_t index;
    RgbaImage image;
  };
  using Submitted = std::pair<int64_t, std::shared_ptr<const Snapshot>>;
  explicit Queues(size_t capacity) : snapshots(capacity), images(capacity) {}
  BoundedQueue<Submitted> snapshots;
  BoundedQueue<Painted> images;
};

FrameRecorder::FrameRecorder(PainterFactory makePainter, FrameSink sink,
                             FrameRecorderOptions options)
    : options_(std::move(options)),
      sink_(std::move(sink)),
      queues_(std::make_unique<Queues>(options_.queueCapacity)),
      nextIndex_(options_.firstIndex) {
  if (!makePainter || !sink_)
    throw std::invalid_argument("FrameRecorder needs a painter and a sink");
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  renderer_ = std::thread(&FrameRecorder::renderLoop, this, std::move(makePainter), &started);
  try {
    ready.get();
  } catch (...) {
    renderer_.join();
    throw;
  }
  const int writers = options_.writerThreads < 1 ? 1 : options_.writerThreads;
  for (int k = 0; k < writers; ++k) writers_.emplace_back(&FrameRecorder::writeLoop, this);
}

FrameRecorder::~FrameRecorder() {
  try {
    finish();
  } catch (...) {
    // The owner did not call finish(); nothing sensible to do with the error here.
  }
}

void FrameRecorder::renderLoop(PainterFactory makePainter, std::promise<void>* started) {
  if (options_.background) lowerThisThreadsPriority();
  std::unique_ptr<FramePainter> painter;
  try {
    painter = makePainter();
    if (!painter) throw std::runtime_error("the frame painter factory returned nothing");
  } catch (...) {
    started->set_exception(std::current_exception());
    return;
  }
  started->set_value();
  while (auto item = queues_->snapshots.pop()) {
    try {
      RgbaImage image = painter->paint(*item->second);
      item->second.reset();  // the snapshot's memory goes back before the PNG is written
      if (queues_->images.push({item->first, std::move(image)}) ==
          BoundedQueue<Queues::Painted>::Pushed::Refused)
        break;
    } catch (...) {
      fail(std::current_exception());
      break;
    }
  }
  painter.reset();  // the GL context dies on the thread that made it
  queues_->images.close();
}

void FrameRecorder::writeLoop() {
  if (options_.background) lowerThisThreadsPriority();
  while (auto frame = queues_->images.pop()) {
    try {
      sink_(frame->index, frame->image);
      ++written_;
    } catch (...) {
      fail(std::current_exception());
      return;
    }
  }
}

void FrameRecorder::fail(std::exception_ptr error) {
  {
    std::lock_guard<std::mutex> lock(errorMutex_);
    if (!error_) error_ = error;
  }
  failed_ = true;
  queues_->snapshots.cancel();
  queues_->images.cancel();
}

void FrameRecorder::rethrowIfFailed() {
  if (!failed_) return;
  std::lock_guard<std::mutex> lock(errorMutex_);
  std::rethrow_exception(error_);
}

int64_t FrameRecorder::submit(std::shared_ptr<const Snapshot> snap) {
  if (!snap) throw std::invalid_argument("FrameRecorder::submit: no snapshot");
  rethrowIfFailed();
  if (finished_) throw std::logic_error("FrameRecorder::submit after finish()");
  const int64_t index = nextIndex_;
  const auto pushed = queues_->snapshots.push({index, std::move(snap)});
  if (pushed == BoundedQueue<Queues::Submitted>::Pushed::Refused) {
    rethrowIfFailed();
    throw std::logic_error("FrameRecorder::submit: the recorder has stopped");
  }
  ++nextIndex_;
  if (pushed == BoundedQueue<Queues::Submitted>::Pushed::AfterWaiting && !waited_.exchange(true) &&
      options_.onFirstWait)
    options_.onFirstWait();
  return index;
}

void FrameRecorder::finish() {
  if (!finished_) {
    finished_ = true;
    queues_->snapshots.close();
    if (renderer_.joinable()) renderer_.join();
    for (auto& w : writers_) w.join();
    writers_.clear();
  }
  rethrowIfFailed();
}

}  // namespace shearlab
