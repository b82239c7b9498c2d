// Seconds on a monotonic clock: for durations (run cost, checkpoint intervals, frame times),
// never for dates.
#pragma once

#include <chrono>

namespace shearlab {

inline double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace shearlab
