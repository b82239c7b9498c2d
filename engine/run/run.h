// One run of a scene in its folder: the simulation, its guards, its log (samples and parameter
// edits as events), its checkpoints, frames and the files written at the end. `shearlab run`
// and the interactive engine thread both drive this one type, so a run started from the window
// writes exactly what a headless run writes. Stepping returns what happened as events (samples
// taken, a guard's diagnosis, the steady state met, the end): a caller that steps in batches
// cannot merge or miss a sampling interval.
#pragma once
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/analysis/steady_state.h"
#include "engine/io/observable_log.h"
#include "engine/io/schedule.h"
#include "engine/io/summary.h"
#include "engine/io/trajectory.h"
#include "engine/physics/simulation.h"
#include "engine/run/snapshot.h"
#include "engine/scene/scene.h"

namespace shearlab {

// Bad input (a folder, checkpoint, field or value that cannot be used): nothing was run.
struct RunInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunStart {
  std::string folder;
  bool force = false;    // overwrite a folder that holds a run
  int threads = 0;       // 0: as many as the system size makes worthwhile
  std::string warmFrom;  // another run's folder: start from its last checkpointed state
  double dumpEvery = 0;  // strain between frames of DIR/trajectory.xyz; 0: none
  // With dumpEvery: each frame's contacts too, in DIR/trajectory.contacts.
  bool dumpContacts = false;
};

// Where frames go (the renderer's recorder in the CLI; nothing in tests).
class SnapshotSink {
 public:
  virtual ~SnapshotSink() = default;
  virtual void submit(std::shared_ptr<const Snapshot> snapshot) = 0;
  virtual void finish() = 0;
};

struct RunEvents {
  int samples = 0;                     // samples taken (and logged) in this call
  std::optional<std::string> failure;  // a guard stopped the run: its diagnosis
  bool steadyReached = false;          // until_steady: the criterion was met, shear ended
  bool shearStarted = false;           // the preparation ended at this call's last step
  bool done = false;                   // the shear has ended
};

// A state kept in memory that the run can go back to (the window's rewind).
struct RewindPoint {
  int64_t step = 0;  // shear step
  double strain = 0, time = 0;
};

struct RunResult {
  SteadyState steady;
  RunCost cost;
};

class Run {
 public:
  static std::unique_ptr<Run> create(const Scene& scene, const RunStart& start);
  static std::unique_ptr<Run> resume(const std::string& folder, bool force, int threads);
  ~Run();

  // Steps until `maxSteps` are done, the shear starts or ends, or a guard fails (the log is
  // complete up to the last sample then). Checkpoints every checkpoint_seconds of wall time.
  RunEvents advance(int64_t maxSteps);
  // A live edit between two steps: validated against the schema (range, and whether it may
  // change while running), applied, and logged as an event line; the checkpoint carries it.
  void setParameter(const std::string& field, const nlohmann::json& value,
                    const std::string& source);
  void checkpoint();
  // summary.json, profiles.json, final.xyz, final.contacts and a last checkpoint.
  RunResult finish();

  // Rewind: keep the last `keep` states in memory, one every `everyStrain` of shear (from
  // strain 0; the current state is kept at once). keep = 0 stops keeping them.
  void keepRewindPoints(int keep, double everyStrain);
  std::vector<RewindPoint> rewindPoints() const;  // oldest first
  // Back to the k-th most recent point (1: the latest): the state, its parameters, the log and
  // the trajectory as they were then (what followed is cut off), and a "rewind" event line.
  // Points after it are dropped; it stays, so rewinding twice returns to the same state.
  void rewind(int k);
  // A new run in `folder` that continues from this state: its log holds this run's lines so
  // far under a header naming the parent (run, step, strain, scene hash), then a "branch"
  // event; it is checkpointed at once. This run is left as it is (not finished).
  std::unique_ptr<Run> branch(const std::string& folder) const;

  // Frames every `everyStrain` of shear strain from the prepared state (strain 0) on; frame k
  // is the state after k frame intervals, so a resumed run continues the series.
  void setFrames(std::unique_ptr<SnapshotSink> sink, double everyStrain);
  int64_t nextFrameIndex() const;
  void finishFrames();

  const Simulation& simulation() const { return *sim_; }
  const Scene& scene() const { return sim_->scene(); }
  const std::string& folder() const { return folder_; }
  std::string path(const char* name) const { return folder_ + "/" + name; }
  double wallSeconds() const;
  // Strain of the last parameter edit of this history (0: none): a steady state of the present
  // parameters is judged on what follows it.
  double lastEditStrain() const { return lastEditStrain_; }
  const std::string& lastCheckpoint() const { return lastCheckpointWhere_; }
  // Called with a line for the user (until_steady met, ...).
  std::function<void(const std::string&)> onMessage;

 private:
  Run() = default;
  void stopIfSteady(RunEvents& events);
  void frameIfDue();
  void startTrajectory(double dumpEvery, bool resuming);
  void trajectoryIfDue();

  std::string folder_;
  std::unique_ptr<Simulation> sim_;
  std::optional<ObservableLog> log_;
  double priorSeconds_ = 0;
  double startedAt_ = 0;  // steady-clock seconds
  double lastCheckpointAt_ = 0;
  int64_t stepsSinceClock_ = 0;  // the wall clock is read every 256 steps, whatever the batch
  std::string lastCheckpointWhere_ = "none yet";
  double nextSteadyCheck_ = 0;
  double lastEditStrain_ = 0;
  std::unique_ptr<SnapshotSink> frames_;
  int64_t framesEverySteps_ = 0, nextFrameStep_ = 0;
  std::optional<TrajectoryWriter> trajectory_;
  std::optional<TrajectorySchedule> trajectorySchedule_;
  double trajectoryEvery_ = 0;
  bool trajectoryContacts_ = false;  // trajectory.contacts beside trajectory.xyz

  struct KeptState {
    RewindPoint point;
    Scene scene;
    std::vector<char> state;  // Simulation::save
    int64_t logBytes = 0;
    double lastEditStrain = 0;
  };
  void keepIfDue();
  void applyScheduleIfDue();
  void skipScheduleDone();  // edits at or before the present strain are in the scene already
  std::vector<Sample> samplesSinceLastEdit() const;
  std::vector<ScheduledEdit> schedule_;
  size_t nextScheduled_ = 0;
  std::vector<KeptState> kept_;  // oldest first
  int keepCount_ = 0;
  double keepEveryStrain_ = 0, nextKeepStrain_ = 0;
};

SteadyCriteria criteriaOf(const Scene& s);

// Makes `dir` (a writable folder); refuses one that holds a run unless resuming or forced.
void prepareOutputFolder(const std::string& dir, bool resuming, bool force);

// What this process may allocate (MemAvailable, cgroup and ulimit -v); refuses a scene that
// would not fit with a message naming N.
void checkMemory(const Scene& s);

}  // namespace shearlab
