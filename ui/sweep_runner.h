// Runs a sweep's points here, `jobs` at a time: each point is a `shearlab run` child process
// (a crash or a numerical failure stays in its point), the points of a chain one after the
// other, each warm-started from the one before, and the chains breadth first (every chain's
// first point before any chain's second), so a sweep stopped early covers the whole plane
// down to some J. Finished points are skipped, started ones
// resume from their checkpoints, failed ones are reported (and rerun with retryFailed).
#pragma once
#include <string>
#include <vector>

#include "engine/run/sweep_plan.h"

namespace shearlab {

struct SweepRunOptions {
  std::string dir;         // the sweep's folder (absolute)
  std::string executable;  // the shearlab binary the points run with
  int jobs = 1;            // points at a time (at most one per chain)
  int threads = 0;         // threads of each point's run; 0: as `shearlab run` chooses
  bool retryFailed = false;
  bool quiet = false;
  std::vector<int> chains;           // the chains to run; empty: all
  std::vector<double> pointSeconds;  // each point's predicted wall time, for the ETA
};

struct SweepOutcome {
  int done = 0, failed = 0;
  int stopSignal = 0;  // a SIGINT / SIGTERM stopped the sweep (points checkpointed)
};

SweepOutcome runSweepHere(const SweepPlan& plan, const SweepRunOptions& options);

}  // namespace shearlab
