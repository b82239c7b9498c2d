#include "engine_thread.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/io/binary_io.h"
#include "engine/io/preset.h"
#include "engine/scene/scene_schema.h"

namespace shearlab {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// Steps taken so far, preparation and shear together. The state's own step counter is no
// measure: it counts preparation steps too and restarts at 0 when the shear starts.
int64_t stepsTaken(const Simulation& sim) {
  return sim.prepSteps() + (sim.shearing() ? sim.state().step : 0);
}

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

EngineCommand::Kind simpleCommand(const std::string& word, bool& known) {
  using K = EngineCommand::Kind;
  known = true;
  if (word == "pause") return K::Pause;
  if (word == "resume") return K::Resume;
  if (word == "checkpoint") return K::Checkpoint;
  if (word == "reset") return K::Reset;
  if (word == "quit") return K::Quit;
  known = false;
  return K::Pause;
}

// The fields a scene change touches, by the schema's text of each value.
std::vector<std::string> changedFields(const Scene& a, const Scene& b) {
  std::vector<std::string> changed;
  for (const FieldSpec& f : sceneFields())
    if (f.valueText(a) != f.valueText(b)) changed.push_back(f.name);
  return changed;
}

}  // namespace

const char* engineScriptCommands() {
  return "pause, resume, step N, speed N, set FIELD VALUE, wait SECONDS, reset, load PRESET, "
         "rewind K, branch DIR, keep K STRAIN, checkpoint, quit";
}

std::optional<EngineCommand> parseScriptLine(const std::string& raw, double& waitSeconds) {
  using K = EngineCommand::Kind;
  waitSeconds = 0;
  const std::string line = trimmed(raw.substr(0, raw.find('#')));
  if (line.empty()) return std::nullopt;
  std::istringstream in(line);
  std::string word;
  in >> word;
  EngineCommand c;
  c.source = "script";
  auto number = [&](const char* what) {
    double v = 0;
    if (!(in >> v)) throw RunInputError("'" + line + "': " + word + " needs " + what);
    return v;
  };
  auto whole = [&](const char* what) {
    const double n = number(what);
    if (n < 0 || n != static_cast<double>(static_cast<int64_t>(n)))
      throw RunInputError("'" + line + "': " + word + " takes a whole number >= 0");
    return static_cast<int64_t>(n);
  };
  auto noMore = [&] {
    std::string extra;
    if (in >> extra) throw RunInputError("'" + line + "': unexpected '" + extra + "'");
  };
  bool simple = false;
  c.kind = simpleCommand(word, simple);
  if (simple) {
  } else if (word == "step" || word == "speed" || word == "rewind") {
    c.kind = word == "step" ? K::Step : word == "speed" ? K::Speed : K::Rewind;
    c.steps =
        whole(word == "rewind" ? "which rewind point (1: the latest)" : "a whole number of steps");
  } else if (word == "keep") {
    c.kind = K::KeepRewind;
    c.steps = whole("how many rewind points to keep");
    c.value = number("the strain between rewind points");
    if (!(c.value.get<double>() > 0)) throw RunInputError("'" + line + "': strain must be > 0");
  } else if (word == "wait") {
    waitSeconds = number("a time in seconds");
    if (!(waitSeconds >= 0)) throw RunInputError("'" + line + "': wait takes seconds >= 0");
    noMore();
    return std::nullopt;
  } else if (word == "load" || word == "branch") {
    c.kind = word == "load" ? K::Load : K::Branch;
    if (!(in >> c.path))
      throw RunInputError("'" + line + "': " + word + " needs " +
                          (word == "load" ? "a preset file" : "a folder"));
  } else if (word == "set") {
    std::string value;
    if (!(in >> c.field >> value)) throw RunInputError("'" + line + "': use set FIELD VALUE");
    c.kind = K::Set;
    c.value = nlohmann::json::parse(value, nullptr, false);
    if (c.value.is_discarded()) c.value = value;  // a bare word is a string, as in --set
  } else {
    throw RunInputError("'" + line + "': unknown command (" + engineScriptCommands() + ")");
  }
  noMore();
  return c;
}

EngineThread::EngineThread(std::unique_ptr<Run> run, bool startPaused, EngineOptions options)
    : options_(options), paused_(startPaused) {
  options_.maxBatch = std::max<int64_t>(1, options_.maxBatch);
  autoBatch_ = std::min(autoBatch_, options_.maxBatch);
  status_.paused = startPaused;
  adopt(std::move(run));
  status_.runGeneration = 0;
  thread_ = std::thread([this] { loop(); });
}

EngineThread::~EngineThread() {
  quit();
}

void EngineThread::send(EngineCommand c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(c));
  }
  wake_.notify_one();
}

void EngineThread::quit() {
  if (!thread_.joinable()) return;
  EngineCommand c;
  c.kind = EngineCommand::Kind::Quit;
  send(c);
  thread_.join();
}

std::shared_ptr<const Snapshot> EngineThread::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  taken_ = true;
  return latest_;
}

void EngineThread::setSnapshotInterval(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  snapshotSeconds_ = seconds;
}

EngineStatus EngineThread::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

bool EngineThread::idleLocked() const {
  const bool ended = stopped_ || status_.done || status_.failure;
  return (queue_.empty() && !busy_ && (status_.pendingSteps == 0 || ended)) || stopped_;
}

void EngineThread::waitIdle() const {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return idleLocked(); });
}

bool EngineThread::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return idleLocked();
}

std::vector<char> EngineThread::savedStateForTests() const {
  std::lock_guard<std::mutex> lock(mutex_);  // the engine touches run_ only after taking it
  BinaryWriter w;
  run_->simulation().save(w);
  return w.bytes();
}

// Engine thread (or the constructor): the new run becomes the current one.
void EngineThread::adopt(std::unique_ptr<Run> run) {
  run_ = std::move(run);
  run_->keepRewindPoints(options_.keepRewind, options_.rewindEvery);
  finished_ = false;
  waiting_.reset();
  auto snap = run_->simulation().snapshot();
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = std::move(snap);
  status_.done = false;
  status_.failure.reset();
  status_.folder = run_->folder();
  status_.waitingForReset.clear();
  status_.history = std::make_shared<const std::vector<Sample>>(run_->simulation().samples());
  ++status_.runGeneration;
}

std::string EngineThread::nextFolderFor(const std::string& sceneName) const {
  const fs::path parent = fs::path(run_->folder()).parent_path();
  for (int k = 1;; ++k) {
    const fs::path dir = parent / (sceneName + (k == 1 ? "" : "-" + std::to_string(k)));
    if (!fs::exists(dir / "observables.jsonl") && !fs::exists(dir / "checkpoint.bin"))
      return dir.string();
  }
}

void EngineThread::startNewRun(const Scene& scene, const std::string& folder) {
  RunStart start;
  start.folder = folder;
  start.threads = options_.threads;
  start.dumpEvery = options_.dumpEvery;
  auto next = Run::create(scene, start);  // throws before anything of the current run changes
  run_->checkpoint();                     // the old run stays resumable
  adopt(std::move(next));
}

void EngineThread::progressLocked(const Simulation& sim) {
  status_.phase = sim.phase();
  status_.step = sim.shearing() ? sim.state().step : 0;
  status_.prepSteps = sim.prepSteps();
  status_.strain = sim.strain();
  status_.samples = static_cast<int64_t>(sim.samples().size());
}

void EngineThread::publish() {
  auto snap = run_->simulation().snapshot();
  const Simulation& sim = run_->simulation();
  auto scene = std::make_shared<const Scene>(sim.scene());
  std::vector<RewindPoint> points = run_->rewindPoints();
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = std::move(snap);
  taken_ = false;
  progressLocked(sim);
  status_.paused = paused_;
  status_.scene = std::move(scene);
  status_.rewindPoints = std::move(points);
  status_.lastEditStrain = run_->lastEditStrain();
  status_.waitingForReset =
      waiting_ ? changedFields(sim.scene(), *waiting_) : std::vector<std::string>{};
  status_.nextScene = waiting_ ? std::make_shared<const Scene>(*waiting_) : status_.scene;
  const auto& samples = sim.samples();
  const auto& shown = status_.history;
  const bool same = shown && shown->size() == samples.size() &&
                    (samples.empty() || shown->back().step == samples.back().step);
  if (!same) status_.history = std::make_shared<const std::vector<Sample>>(samples);
}

void EngineThread::apply(const EngineCommand& c) {
  using K = EngineCommand::Kind;
  std::string message;
  try {
    switch (c.kind) {
      case K::Pause:
        paused_ = true;
        break;
      case K::Resume:
        paused_ = false;
        break;
      case K::Step:
        pendingSteps_ += c.steps;
        break;
      case K::Speed:
        batch_ = c.steps;  // 0: sized by time
        break;
      case K::Set: {
        const FieldSpec* f = findField(c.field);
        if (f && !f->editable) {
          // Validated now, applied by the next reset.
          const Scene base = waiting_ ? *waiting_ : run_->scene();
          Scene next;
          try {
            next = sceneFromJson(nlohmann::json{{c.field, c.value}}, "edit of '" + c.field + "'",
                                 base);
          } catch (const PresetError& e) {
            throw RunInputError(e.what());
          }
          next.name = base.name;
          waiting_ = next;
          message = "'" + c.field + "' needs a new run: applied at reset";
        } else {
          run_->setParameter(c.field, c.value, c.source);
          if (waiting_) {  // keep the waiting scene in step with the live edit
            Scene next = sceneFromJson(nlohmann::json{{c.field, c.value}}, "edit", *waiting_);
            next.name = waiting_->name;
            waiting_ = next;
          }
        }
        break;
      }
      case K::Checkpoint:
        run_->checkpoint();
        message = "checkpoint: " + run_->lastCheckpoint();
        break;
      case K::Reset: {
        const Scene scene = waiting_ ? *waiting_ : run_->scene();
        startNewRun(scene, nextFolderFor(scene.name));
        message = "reset: a new run in " + run_->folder();
        break;
      }
      case K::Load: {
        Scene scene;
        try {
          scene = loadPreset(c.path);
        } catch (const std::exception& e) {
          throw RunInputError(e.what());
        }
        startNewRun(scene, nextFolderFor(scene.name));
        message = "loaded " + c.path + " into " + run_->folder();
        break;
      }
      case K::Rewind:
        run_->rewind(static_cast<int>(c.steps));
        finished_ = false;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          status_.done = false;
          status_.failure.reset();
        }
        message = "rewound to strain " + std::to_string(run_->simulation().strain());
        break;
      case K::Branch: {
        auto child = run_->branch(c.path);
        run_->checkpoint();
        const Scene scene = waiting_ ? *waiting_ : Scene{};
        const bool hadWaiting = waiting_.has_value();
        adopt(std::move(child));
        if (hadWaiting) waiting_ = scene;
        message = "branched into " + run_->folder();
        break;
      }
      case K::KeepRewind:
        options_.keepRewind = static_cast<int>(c.steps);
        options_.rewindEvery = c.value.get<double>();
        run_->keepRewindPoints(options_.keepRewind, options_.rewindEvery);
        break;
      case K::Quit:
        quit_ = true;
        break;
    }
    if (!message.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.lastMessage = message;
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.lastError = e.what();
    ++status_.refused;
  }
}

void EngineThread::loop() {
  auto lastPublish = Clock::now();
  while (true) {
    std::deque<EngineCommand> commands;
    bool failed;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const bool stepping = !paused_ || pendingSteps_ > 0;
      const bool canStep = !finished_ && !status_.failure;
      if (queue_.empty() && !(stepping && canStep))
        wake_.wait_for(lock, std::chrono::milliseconds(50), [this] { return !queue_.empty(); });
      // In order; after a command that asks for steps the rest waits until they are stepped
      // (`step 5` then `set mu_p 1`: the edit comes after the fifth step). Quit never waits.
      const bool quitting = std::any_of(queue_.begin(), queue_.end(), [](const EngineCommand& c) {
        return c.kind == EngineCommand::Kind::Quit;
      });
      if (quitting) {
        EngineCommand q;
        q.kind = EngineCommand::Kind::Quit;
        commands.push_back(q);
        queue_.clear();
      }
      bool held = pendingSteps_ > 0 && canStep;
      while (!quitting && !held && !queue_.empty()) {
        commands.push_back(std::move(queue_.front()));
        queue_.pop_front();
        held = commands.back().kind == EngineCommand::Kind::Step && commands.back().steps > 0 &&
               canStep;
      }
      busy_ = !commands.empty();
    }
    for (const auto& c : commands) {
      apply(c);
      std::lock_guard<std::mutex> lock(mutex_);
      ++status_.commandsApplied;
      status_.pendingSteps = pendingSteps_;
    }
    if (!commands.empty()) {
      publish();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        busy_ = false;
      }
      idle_.notify_all();
    }
    if (quit_) break;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      failed = status_.failure.has_value();
    }
    if (finished_ || failed) continue;
    // Exactly the steps asked for while paused; batches of `batch_` while running.
    const bool paused = paused_ && pendingSteps_ == 0;
    if (paused) continue;
    const int64_t n = paused_      ? std::min(pendingSteps_, autoBatch_)
                      : batch_ > 0 ? batch_
                                   : autoBatch_;
    const int64_t before = stepsTaken(run_->simulation());
    const auto batchStart = Clock::now();
    const RunEvents events = run_->advance(n);
    // Batches of about a quarter of the snapshot interval: commands wait at most that long,
    // and a large system still shows the window a new state every interval.
    const double took = std::chrono::duration<double>(Clock::now() - batchStart).count();
    if (took > 0 && n > 0) {
      double interval;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        interval = snapshotSeconds_;
      }
      const double perStep = took / double(n);
      const double want = std::max(1e-3, interval / 4) / perStep;
      autoBatch_ = std::clamp<int64_t>(std::llround(want), 1, options_.maxBatch);
    }
    const int64_t done = stepsTaken(run_->simulation()) - before;
    pendingSteps_ -= std::min(pendingSteps_, done > 0 ? done : n);  // stepping counts them off
    const bool ended = events.done && !finished_;
    if (ended) {
      run_->finishFrames();
      run_->finish();
      finished_ = true;
    }
    double interval;
    bool taken;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      interval = snapshotSeconds_;
      taken = taken_;
    }
    const double since = std::chrono::duration<double>(Clock::now() - lastPublish).count();
    // The last state is published before the end or failure is: a reader who sees either
    // then reads the state it ended in.
    if (finished_ || events.failure || paused_ || (since >= interval && taken)) {
      publish();
      lastPublish = Clock::now();
    }
    {
      const Simulation& sim = run_->simulation();
      std::lock_guard<std::mutex> lock(mutex_);
      status_.pendingSteps = pendingSteps_;
      progressLocked(sim);  // cheap: kept current even when no snapshot is taken
      if (events.failure) status_.failure = events.failure;
      if (ended) {
        status_.done = true;
        status_.lastMessage = "the run ended: " + run_->folder() + "/summary.json";
      }
    }
    idle_.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
    busy_ = false;
    stopped_ = true;
  }
  idle_.notify_all();
}

}  // namespace shearlab
