// A sweep: many ordinary runs of one base preset, each point in its own folder. Points that
// differ only in J form a chain, run from the largest J down, each warm-started from the
// previous point's final state, so low J is reached without a fresh pile each time. The plan
// is pure data: the local scheduler (`shearlab sweep`), a Slurm job array and `--collect`
// read the same plan, so whatever ran the points, the table is the same.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

// A sweep file problem: the message names the file and the field.
struct SweepError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SweepPoint {
  int index = 0;  // row of the table: grid order (mu_p outer, J inner), then `points`
  int chain = 0;
  int positionInChain = 0;
  std::string name;  // folder under DIR/points/
  // Overrides on the base preset, as `shearlab run --set KEY=VALUE` takes them: the sweep's
  // `set`, then the point's own fields.
  std::vector<std::pair<std::string, nlohmann::json>> fields;
  Scene scene;  // base preset with the overrides, validated
};

struct SweepPlan {
  std::string file;        // the sweep file
  std::string presetFile;  // the base preset, resolved (absolute)
  std::string description;
  bool warmStart = true;
  std::vector<std::string> varied;  // the fields the grid and points set (folder names)
  std::vector<SweepPoint> points;
  std::vector<std::vector<int>> chains;  // point indices, in the order they run

  const SweepPoint* point(const std::string& name) const;
  // The point a chain member warm-starts from: the chain's previous point, or -1.
  int previousInChain(const SweepPoint& p) const;
};

// Reads and validates a sweep file. `resolvePreset` turns the `preset` field (a file or a
// preset name) into a file; a relative file is first looked for beside the sweep file.
//   { "description": "...", "preset": "demo", "set": {"N": 400, "strain": 12},
//     "grid": {"mu_p": [0, 0.1, 1], "J": [0.1, 0.01]}, "points": [{"mu_p": 10, "J": 0.1}],
//     "warm_start": true }
// Sweep files are named sweep-*.json, so that they can sit among the presets (presets/
// sweep-quick.json) and every lister of presets tells the two apart without parsing.
bool isSweepFile(const std::string& path);

SweepPlan loadSweep(const std::string& file,
                    const std::function<std::string(const std::string&)>& resolvePreset);

// `shearlab run` arguments for a point (after the executable): a fresh start (warm-started
// from `fromDir` if not empty) or a resume. Folders as given (absolute for Slurm).
std::vector<std::string> pointRunArguments(const SweepPlan& plan, const SweepPoint& p,
                                           const std::string& pointDir, const std::string& fromDir,
                                           int threads);
std::vector<std::string> pointResumeArguments(const std::string& pointDir, int threads);

// What DIR/points/NAME/sweep_point.json records of how a point was started: a rerun of the
// sweep refuses a folder made from other settings instead of mixing them into one table.
nlohmann::json pointRecord(const SweepPlan& plan, const SweepPoint& p);

}  // namespace shearlab
