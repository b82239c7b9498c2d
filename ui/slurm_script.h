// A sweep as a Slurm job array: one array task per chain of points, each task running that
// chain with the same `shearlab sweep --chain K` (and so the same `shearlab run` per point) as
// a local sweep; `shearlab sweep --collect DIR` then gathers the table.
#pragma once
#include <string>

#include "engine/run/sweep_plan.h"

namespace shearlab {

struct SlurmOptions {
  std::string partition;  // empty: the cluster's default
  std::string time;       // per task, Slurm's format (e.g. 2:00:00); empty: the default
  int cpusPerTask = 1;
  std::string jobName = "shearlab-sweep";
};

// The batch script. Paths must be absolute: tasks start wherever Slurm starts them.
std::string slurmArrayScript(const SweepPlan& plan, const SlurmOptions& o,
                             const std::string& executable, const std::string& sweepInput,
                             const std::string& sweepDir);

}  // namespace shearlab
