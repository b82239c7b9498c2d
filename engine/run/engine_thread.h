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

#include "run.h"

namespace shearlab {

struct EngineCommand {
  enum class Kind { Pause, Resume, Step, Set, Checkpoint, Speed, Quit };
  Kind kind = Kind::Pause;
  int64_t steps = 0;     // Step: exactly this many; Speed: steps per batch (0: as fast as can)
  std::string field;     // Set
  nlohmann::json value;  // Set
  std::string source = "window";
};

// One line of a script (`pause`, `resume`, `step 5`, `set mu_p 1.0`, `speed 200`,
// `checkpoint`, `quit`; `#` starts a comment). `wait SECONDS` is the script runner's, not a
// command: it comes back as nullopt with `waitSeconds` set. Throws RunInputError naming the
// line's problem.
std::optional<EngineCommand> parseScriptLine(const std::string& line, double& waitSeconds);

struct EngineStatus {
  int64_t step = 0;  // shear steps done (preparation: 0)
  double strain = 0;
  int64_t samples = 0;
  bool paused = false;
  bool done = false;                   // the shear ended (final files written)
  std::optional<std::string> failure;  // a guard stopped the run
  std::string lastError;               // the last refused command, with the reason
  int64_t commandsApplied = 0;
  int64_t pendingSteps = 0;  // asked for by `step N` and not yet done
};

class EngineThread {
 public:
  // Starts stepping at once unless `startPaused`.
  explicit EngineThread(std::unique_ptr<Run> run, bool startPaused = false);
  ~EngineThread();  // quits and joins
  EngineThread(const EngineThread&) = delete;
  EngineThread& operator=(const EngineThread&) = delete;

  void send(EngineCommand c);
  void quit();  // sends Quit and joins
  // The latest published snapshot; a new one after every command that steps, every batch
  // when `snapshotSeconds` have passed, and at the end.
  std::shared_ptr<const Snapshot> latest() const;
  void setSnapshotInterval(double seconds);
  EngineStatus status() const;
  // Blocks until every command sent so far has been applied and every `step N` stepped (or the
  // run has ended or failed): for tests and scripts.
  void waitIdle() const;

 private:
  void loop();
  void apply(const EngineCommand& c);
  void publish();

  std::unique_ptr<Run> run_;  // touched by the engine thread only, after construction
  mutable std::mutex mutex_;
  mutable std::condition_variable wake_, idle_;
  std::deque<EngineCommand> queue_;
  std::shared_ptr<const Snapshot> latest_;
  EngineStatus status_;
  int64_t pendingSteps_ = 0;  // engine thread only
  int64_t batch_ = 256;       // engine thread only
  bool paused_ = false;       // engine thread only
  bool quit_ = false;         // engine thread only
  bool busy_ = false;         // guarded by mutex_: a command is being applied
  bool stopped_ = false;      // guarded by mutex_: the loop has ended
  double snapshotSeconds_ = 1.0 / 30;
  std::thread thread_;
};

}  // namespace shearlab
