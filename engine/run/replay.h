// Replays a run's log headless: the same scene from the same start, its parameter edits applied
// at the steps they were made (from the window, a script or a replay), up to its last sample;
// every sample is compared with the log's. Rewind and branch events need nothing: the log holds
// only the history that led to its end, and a rewound state is the state the run had then.
#pragma once
#include <optional>
#include <string>

#include "run.h"

namespace shearlab {

struct ReplayReport {
  std::string folder;                     // where the replay wrote its run
  size_t samples = 0;                     // compared
  size_t edits = 0;                       // "set" events applied
  std::optional<std::string> difference;  // the first sample that differs, or a guard's stop
};

// Throws RunInputError for a folder without a readable log.
ReplayReport replayRun(const std::string& sourceDir, const RunStart& start);

}  // namespace shearlab
