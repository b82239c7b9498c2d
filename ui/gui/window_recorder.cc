#include "window_recorder.h"

#include <filesystem>
#include <fstream>

#include "render/frame_files.h"
#include "render/png_io.h"

namespace shearlab {
namespace {

constexpr size_t kMaxPending = 8;  // ~30 MB at 1000 x 1000: enough to ride out a slow write

}  // namespace

WindowRecorder::WindowRecorder() : thread_([this] { loop(); }) {}

WindowRecorder::~WindowRecorder() {
  stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void WindowRecorder::start(const std::string& folder) {
  std::filesystem::create_directories(folder);
  std::lock_guard<std::mutex> lock(mutex_);
  folder_ = folder;
  nextIndex_ = nextFrameIndex(folder);
  recording_ = true;
}

void WindowRecorder::stop() {
  std::unique_lock<std::mutex> lock(mutex_);
  recording_ = false;
  drained_.wait(lock, [this] { return queue_.empty() && !busy_; });
}

void WindowRecorder::submit(RgbaImage image, nlohmann::json what) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!recording_) return;
    if (queue_.size() >= kMaxPending) {
      ++dropped_;
      return;
    }
    queue_.push_back({std::move(image), std::move(what), nextIndex_++});
  }
  wake_.notify_one();
}

int64_t WindowRecorder::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

int64_t WindowRecorder::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

std::string WindowRecorder::lastError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lastError_;
}

void WindowRecorder::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return quit_ || !queue_.empty(); });
    if (queue_.empty() && quit_) return;
    Frame f = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    const std::string folder = folder_;
    lock.unlock();
    std::string error;
    try {
      const std::string png = framePath(folder, f.index);
      writePng(png, f.image);
      f.what["frame"] = std::filesystem::path(png).filename().string();
      std::ofstream log(folder + "/record.jsonl", std::ios::app);
      log << f.what.dump() << "\n";
      if (!log.flush()) error = "cannot write " + folder + "/record.jsonl";
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    busy_ = false;
    if (error.empty())
      ++written_;
    else
      lastError_ = error;
    if (queue_.empty()) drained_.notify_all();
  }
}

}  // namespace shearlab
