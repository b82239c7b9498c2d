#include "slurm_script.h"

#include <sstream>

namespace shearlab {

namespace {
// Single-quoted for bash, so folders with spaces survive.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string slurmArrayScript(const SweepPlan& plan, const SlurmOptions& o,
                             const std::string& executable, const std::string& sweepInput,
                             const std::string& sweepDir) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# shearlab sweep " << plan.file << " as a Slurm job array: " << plan.points.size()
    << " points in " << plan.chains.size() << " chains, one array task per chain.\n"
    << "# Submit: sbatch " << sweepDir << "/slurm/sweep.sbatch\n"
    << "# Then:   " << executable << " sweep --collect " << sweepDir << "\n"
    << "#SBATCH --job-name=" << o.jobName << "\n"
    << "#SBATCH --array=0-" << plan.chains.size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpusPerTask << "\n"
    << "#SBATCH --output=" << sweepDir << "/slurm/chain_%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  s << "set -euo pipefail\n"
    << "# A task killed at its time limit leaves checkpoints: resubmitting resumes them.\n"
    << "exec " << quoted(executable) << " sweep " << quoted(sweepInput) << " --out "
    << quoted(sweepDir) << " --chain \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-"
    << o.cpusPerTask << "}\"\n";
  return s.str();
}

}  // namespace shearlab
