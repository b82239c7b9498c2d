#include "frame_stats.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

namespace shearlab {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace

void FrameStats::add(double now, const EngineStatus& status, const Snapshot& shown) {
  frameTimes_.push_back(now);
  grains_ = shown.size();
  const bool shearing = shown.phase == Phase::Shear && !status.paused && !status.done;
  if (shearing && shearStartTime_ < 0) {
    shearStartTime_ = now;
    shearStartStep_ = status.step;
  }
  if (shearing) {
    lastTime_ = now;
    lastStep_ = status.step;
  }
}

void FrameStats::write(const std::string& path, const std::string& gl, int64_t viewRedraws) const {
  std::vector<double> intervals;
  for (size_t k = 1; k < frameTimes_.size(); ++k)
    intervals.push_back(frameTimes_[k] - frameTimes_[k - 1]);
  const double median = quantile(intervals, 0.5);
  const double seconds = lastTime_ - shearStartTime_;
  const double steps = static_cast<double>(lastStep_ - shearStartStep_);
  nlohmann::ordered_json j;
  j["frames"] = frameTimes_.size();
  j["seconds"] = frameTimes_.empty() ? 0.0 : frameTimes_.back() - frameTimes_.front();
  j["frames_per_s_median"] = median > 0 ? 1 / median : 0.0;
  j["frame_ms_median"] = 1e3 * median;
  j["frame_ms_p90"] = 1e3 * quantile(intervals, 0.9);
  j["view_redraws_per_s"] =
      j["seconds"].get<double>() > 0 ? double(viewRedraws) / j["seconds"].get<double>() : 0.0;
  j["grains"] = grains_;
  j["engine_shear_seconds"] = seconds;
  j["engine_shear_steps"] = steps;
  j["engine_particle_steps_per_s"] = seconds > 0 ? steps * double(grains_) / seconds : 0.0;
  j["gl"] = gl;
  std::ofstream(path) << j.dump(2) << "\n";
}

}  // namespace shearlab
