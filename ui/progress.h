// Progress on stderr: a live bar with strain done and ETA on a terminal, plain periodic lines
// otherwise (logs of batch jobs stay readable).
#pragma once
#include <chrono>
#include <string>

namespace shearlab {

class Simulation;

class Progress {
 public:
  Progress(bool enabled, bool terminal);
  // Cheap to call every step; redraws at most a few times a second.
  void update(const Simulation& sim);
  void finish(const Simulation& sim);
  void message(const std::string& line);  // a line that does not break the bar

 private:
  std::string describe(const Simulation& sim, double elapsed);
  void startShearTimer(const Simulation& sim);
  bool enabled_, terminal_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
  bool shearTimerStarted_ = false;
  std::chrono::steady_clock::time_point shearStart_;
  long long shearStepAtStart_ = 0;
  long long calls_ = 0;
  bool barVisible_ = false;
};

std::string formatDuration(double seconds);

}  // namespace shearlab
