// Record: the main view's pixels as PNG frames (frame_NNNNNN.png, as the headless writer names
// them) and record.jsonl, one line per frame saying what was on screen. Encoding happens on
// its own thread; when it falls behind, frames are dropped and counted, never the window slowed.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "render/image.h"

namespace shearlab {

class WindowRecorder {
 public:
  WindowRecorder();
  ~WindowRecorder();  // stops and drains
  WindowRecorder(const WindowRecorder&) = delete;
  WindowRecorder& operator=(const WindowRecorder&) = delete;

  // Starts writing into `folder` (created), continuing its frame numbers. Throws on a folder
  // that cannot be made.
  void start(const std::string& folder);
  void stop();  // waits for the frames already taken
  bool recording() const { return recording_; }
  const std::string& folder() const { return folder_; }
  // One frame: its pixels and a JSON object describing it (step, strain, colour mode, ...).
  void submit(RgbaImage image, nlohmann::json what);
  int64_t written() const;
  int64_t dropped() const;
  std::string lastError() const;

 private:
  void loop();
  struct Frame {
    RgbaImage image;
    nlohmann::json what;
    int64_t index;
  };
  bool recording_ = false;
  std::string folder_;
  int64_t nextIndex_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable wake_, drained_;
  std::deque<Frame> queue_;
  bool busy_ = false, quit_ = false;
  int64_t written_ = 0, dropped_ = 0;
  std::string lastError_;
  std::thread thread_;
};

}  // namespace shearlab
