// What the window costs: the time between frames, and the engine's shear steps per second
// while the window draws, for `shearlab gui --stats FILE` and bench/gui_frame_rate.sh.
#pragma once
#include <string>
#include <vector>

#include "engine/run/engine_thread.h"

namespace shearlab {

class FrameStats {
 public:
  // Once per frame; the engine's rate counts from the first frame that shows the shear.
  void add(double nowSeconds, const EngineStatus& status, const Snapshot& shown);
  void write(const std::string& path, const std::string& gl, int64_t viewRedraws) const;

 private:
  std::vector<double> frameTimes_;
  double shearStartTime_ = -1, lastTime_ = 0;
  int64_t shearStartStep_ = 0, lastStep_ = 0;
  size_t grains_ = 0;
};

}  // namespace shearlab
