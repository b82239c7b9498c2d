#include "engine_thread.h"

#include <chrono>
#include <sstream>

namespace shearlab {
namespace {

using Clock = std::chrono::steady_clock;

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

std::optional<EngineCommand> parseScriptLine(const std::string& raw, double& waitSeconds) {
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
  auto noMore = [&] {
    std::string extra;
    if (in >> extra) throw RunInputError("'" + line + "': unexpected '" + extra + "'");
  };
  if (word == "pause" || word == "resume" || word == "checkpoint" || word == "quit") {
    c.kind = word == "pause"        ? EngineCommand::Kind::Pause
             : word == "resume"     ? EngineCommand::Kind::Resume
             : word == "checkpoint" ? EngineCommand::Kind::Checkpoint
                                    : EngineCommand::Kind::Quit;
  } else if (word == "step" || word == "speed") {
    const double n = number("a whole number of steps");
    if (n < 0 || n != static_cast<double>(static_cast<int64_t>(n)))
      throw RunInputError("'" + line + "': " + word + " takes a whole number >= 0");
    c.kind = word == "step" ? EngineCommand::Kind::Step : EngineCommand::Kind::Speed;
    c.steps = static_cast<int64_t>(n);
  } else if (word == "wait") {
    waitSeconds = number("a time in seconds");
    if (!(waitSeconds >= 0)) throw RunInputError("'" + line + "': wait takes seconds >= 0");
    noMore();
    return std::nullopt;
  } else if (word == "set") {
    std::string value;
    if (!(in >> c.field >> value)) throw RunInputError("'" + line + "': use set FIELD VALUE");
    c.kind = EngineCommand::Kind::Set;
    c.value = nlohmann::json::parse(value, nullptr, false);
    if (c.value.is_discarded()) c.value = value;  // a bare word is a string, as in --set
  } else {
    throw RunInputError("'" + line +
                        "': unknown command (pause, resume, step N, speed N, set FIELD VALUE, "
                        "wait SECONDS, checkpoint, quit)");
  }
  noMore();
  return c;
}

EngineThread::EngineThread(std::unique_ptr<Run> run, bool startPaused)
    : run_(std::move(run)), paused_(startPaused) {
  status_.paused = startPaused;
  latest_ = run_->simulation().snapshot();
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

void EngineThread::waitIdle() const {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] {
    const bool ended = stopped_ || status_.done || status_.failure;
    return (queue_.empty() && !busy_ && (status_.pendingSteps == 0 || ended)) || stopped_;
  });
}

void EngineThread::publish() {
  auto snap = run_->simulation().snapshot();
  const Simulation& sim = run_->simulation();
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = std::move(snap);
  status_.step = sim.state().step;
  status_.strain = sim.strain();
  status_.samples = static_cast<int64_t>(sim.samples().size());
  status_.paused = paused_;
}

void EngineThread::apply(const EngineCommand& c) {
  try {
    switch (c.kind) {
      case EngineCommand::Kind::Pause:
        paused_ = true;
        break;
      case EngineCommand::Kind::Resume:
        paused_ = false;
        break;
      case EngineCommand::Kind::Step:
        pendingSteps_ += c.steps;
        break;
      case EngineCommand::Kind::Speed:
        batch_ = c.steps > 0 ? c.steps : 256;
        break;
      case EngineCommand::Kind::Set:
        run_->setParameter(c.field, c.value, c.source);
        break;
      case EngineCommand::Kind::Checkpoint:
        run_->checkpoint();
        break;
      case EngineCommand::Kind::Quit:
        quit_ = true;
        break;
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.lastError = e.what();
  }
}

void EngineThread::loop() {
  auto lastPublish = Clock::now();
  bool finished = false;
  while (true) {
    std::deque<EngineCommand> commands;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const bool stepping = !paused_ || pendingSteps_ > 0;
      const bool canStep = !finished && !status_.failure;
      if (queue_.empty() && !(stepping && canStep))
        wake_.wait_for(lock, std::chrono::milliseconds(50), [this] { return !queue_.empty(); });
      commands.swap(queue_);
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
    if (finished || status_.failure) continue;
    // Exactly the steps asked for while paused; batches of `batch_` while running.
    const bool paused = paused_ && pendingSteps_ == 0;
    if (paused) continue;
    const int64_t n = paused_ ? pendingSteps_ : batch_;
    const int64_t before = run_->simulation().state().step + run_->simulation().prepSteps();
    const RunEvents events = run_->advance(n);
    const int64_t done = run_->simulation().state().step + run_->simulation().prepSteps() - before;
    pendingSteps_ -= std::min(pendingSteps_, done > 0 ? done : n);  // stepping counts them off
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.pendingSteps = pendingSteps_;
      if (events.failure) status_.failure = events.failure;
    }
    if (events.done && !finished) {
      run_->finishFrames();
      run_->finish();
      finished = true;
      std::lock_guard<std::mutex> lock(mutex_);
      status_.done = true;
    }
    double interval;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      interval = snapshotSeconds_;
    }
    if (finished || events.failure || paused_ ||
        std::chrono::duration<double>(Clock::now() - lastPublish).count() >= interval) {
      publish();
      lastPublish = Clock::now();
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
