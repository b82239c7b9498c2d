// The engine on its own thread: it owns a Run and steps it; the window (or a script, or a
// test) sends commands through a thread-safe queue, applied only between two steps, and reads
// immutable snapshots the engine publishes. The engine never waits for its readers; quit
// joins the thread within one batch of steps.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "run.h"

namespace shearlab {

struct EngineCommand {
  enum class Kind {
    Pause,
    Resume,
    Step,        // exactly `steps` more steps
    Set,         // `field` = `value`; fields that need a rebuild wait for Reset
    Checkpoint,  // checkpoint.bin now
    Speed,       // `steps` per batch (0: sized so a batch takes a quarter snapshot interval)
    Reset,       // a new run of the current parameters (with the waiting rebuild fields)
    Load,        // a new run of the preset at `path`
    Rewind,      // back to the `steps`-th most recent rewind point (1: the latest)
    Branch,      // continue in a new run folder `path` (its header names this run)
    KeepRewind,  // keep `steps` rewind points, one every `value` (strain)
    Quit
  };
  Kind kind = Kind::Pause;
  int64_t steps = 0;
  std::string field;     // Set
  nlohmann::json value;  // Set, KeepRewind
  std::string path;      // Load, Branch
  std::string source = "window";
};

// One line of a script (`pause`, `resume`, `step 5`, `set mu_p 1.0`, `speed 200`, `reset`,
// `load PRESET`, `rewind 1`, `branch DIR`, `keep K STRAIN`, `checkpoint`, `quit`; `#` starts a
// comment). `wait SECONDS` is the script runner's, not a command: it comes back as nullopt with
// `waitSeconds` set. Throws RunInputError naming the line's problem.
std::optional<EngineCommand> parseScriptLine(const std::string& line, double& waitSeconds);
// The engine's script commands, for usage texts.
const char* engineScriptCommands();

struct EngineOptions {
  int threads = 1;           // of every run the engine starts (reset, load)
  double dumpEvery = 0;      // their trajectory spacing (RunStart::dumpEvery)
  int keepRewind = 10;       // rewind points kept in memory
  double rewindEvery = 0.5;  // strain between them
  int64_t maxBatch = 4096;   // most steps per batch (batches are sized by time below it)
};

struct EngineStatus {
  Phase phase = Phase::Sediment;
  int64_t step = 0;       // shear steps done (0 while preparing)
  int64_t prepSteps = 0;  // preparation steps done
  double strain = 0;
  int64_t samples = 0;
  bool paused = false;
  bool done = false;                   // the shear ended (final files written)
  std::optional<std::string> failure;  // a guard stopped the run
  std::string lastError;               // the last refused command, with the reason
  int64_t refused = 0;                 // commands refused so far
  std::string lastMessage;             // the last thing worth telling the user
  int64_t commandsApplied = 0;
  int64_t pendingSteps = 0;                  // asked for by `step N` and not yet done
  int runGeneration = 0;                     // +1 at every reset, load or branch (a new folder)
  std::string folder;                        // where the current run writes
  std::shared_ptr<const Scene> scene;        // its parameters now
  std::vector<std::string> waitingForReset;  // fields set that need a rebuild
  std::shared_ptr<const Scene> nextScene;    // what a reset starts (the waiting fields in)
  double lastEditStrain = 0;                 // Run::lastEditStrain
  std::vector<RewindPoint> rewindPoints;     // oldest first
  std::shared_ptr<const std::vector<Sample>> history;  // every sample of the current run
};

class EngineThread {
 public:
  // Starts stepping at once unless `startPaused`.
  EngineThread(std::unique_ptr<Run> run, bool startPaused = false, EngineOptions options = {});
  ~EngineThread();  // quits and joins
  EngineThread(const EngineThread&) = delete;
  EngineThread& operator=(const EngineThread&) = delete;

  void send(EngineCommand c);
  void quit();  // sends Quit and joins
  // The latest published snapshot; a new one after every command, at the end, and while
  // running every `snapshotSeconds` once the previous one has been read (a slow reader costs
  // the engine no snapshots it never sees).
  std::shared_ptr<const Snapshot> latest() const;
  void setSnapshotInterval(double seconds);
  EngineStatus status() const;
  // Blocks until every command sent so far has been applied and every `step N` stepped (or the
  // run has ended or failed): for tests and scripts.
  void waitIdle() const;
  // True when waitIdle() would not block.
  bool idle() const;
  // The engine's own state, saved (Simulation::save) while idle: for tests that compare runs.
  std::vector<char> savedStateForTests() const;

 private:
  void loop();
  void apply(const EngineCommand& c);
  void publish();
  void progressLocked(const Simulation& sim);  // step, strain, samples; mutex_ held
  void startNewRun(const Scene& scene, const std::string& folder);
  void adopt(std::unique_ptr<Run> run);
  std::string nextFolderFor(const std::string& sceneName) const;
  bool idleLocked() const;

  std::unique_ptr<Run> run_;  // touched by the engine thread only, after construction
  EngineOptions options_;
  mutable std::mutex mutex_;
  mutable std::condition_variable wake_, idle_;
  std::deque<EngineCommand> queue_;
  std::shared_ptr<const Snapshot> latest_;
  EngineStatus status_;
  std::optional<Scene> waiting_;  // engine thread only: the parameters the next reset uses
  int64_t pendingSteps_ = 0;      // engine thread only
  int64_t batch_ = 0;             // engine thread only: steps per batch (0: sized by time)
  int64_t autoBatch_ = 64;        // engine thread only: steps that take ~1/4 snapshot interval
  bool paused_ = false;           // engine thread only
  bool finished_ = false;         // engine thread only: the current run's files are written
  bool quit_ = false;             // engine thread only
  bool busy_ = false;             // guarded by mutex_: a command is being applied
  bool stopped_ = false;          // guarded by mutex_: the loop has ended
  double snapshotSeconds_ = 1.0 / 30;
  mutable bool taken_ = true;  // guarded by mutex_: latest() has been read since the last publish
  std::thread thread_;
};

}  // namespace shearlab
