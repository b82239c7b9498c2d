// The state of a sweep's points, read from their folders alone (so a rerun, a Slurm array and
// `--collect` agree), and the table gathered from their summaries: DIR/sweep.csv and
// DIR/sweep.json, one row per point with its parameters, every steady-state mean and error,
// whether the steady criterion was met, and the cost.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/run/sweep_plan.h"

namespace shearlab {

enum class PointState { Pending, Resumable, Done, Failed };
const char* pointStateName(PointState s);

struct PointStatus {
  PointState state = PointState::Pending;
  std::string diagnosis;  // Failed: why (the run's last words)
};

std::string pointFolder(const std::string& sweepDir, const SweepPoint& p);
PointStatus pointStatus(const std::string& sweepDir, const SweepPoint& p);
// Marks a point failed with the run's exit code and last lines, or clears the mark.
void markFailed(const std::string& sweepDir, const SweepPoint& p, int exitCode,
                const std::string& diagnosis);
void clearFailed(const std::string& sweepDir, const SweepPoint& p);

// The table's columns in order: point, chain, status, steady, the parameters, the means and
// errors, the cost, the folder, then any other field the points differ in.
std::vector<std::string> sweepColumns(const SweepPlan& plan);
// One row per point (null where a point has no value, e.g. not run yet).
nlohmann::json sweepRows(const SweepPlan& plan, const std::string& sweepDir);
// Writes DIR/sweep.csv and DIR/sweep.json (atomically); returns the rows.
nlohmann::json writeSweepTable(const SweepPlan& plan, const std::string& sweepDir);

}  // namespace shearlab
