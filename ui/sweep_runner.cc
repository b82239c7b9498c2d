#include "sweep_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/io/checkpoint.h"
#include "engine/run/sweep_table.h"
#include "progress.h"
#include "signals.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A chain being worked through: the point whose run is under way, if any.
struct ChainCursor {
  int chain = 0;
  size_t next = 0;  // position in the chain of the next point to look at
  pid_t pid = -1;
  int point = -1;
  Clock::time_point started;
};

// The lines of a point's run.log that say what went wrong (the run's "shearlab:" lines).
std::string lastWords(const std::string& logFile) {
  std::ifstream in(logFile);
  std::deque<std::string> kept;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("shearlab", 0) == 0) {
      kept.push_back(line);
      if (kept.size() > 4) kept.pop_front();
    }
  std::string s;
  for (const auto& l : kept) s += (s.empty() ? "" : " | ") + l;
  return s.empty() ? "no message (see " + logFile + ")" : s;
}

pid_t startChild(const std::string& exe, const std::vector<std::string>& args,
                 const std::string& logFile) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(exe.c_str(), argv.data());
  std::fprintf(stderr, "shearlab sweep: cannot run %s\n", exe.c_str());
  _exit(127);
}

class SweepRunner {
 public:
  SweepRunner(const SweepPlan& plan, const SweepRunOptions& o) : plan_(plan), o_(o) {}
  SweepOutcome run();

 private:
  bool startNextPoint(ChainCursor& c);  // false: the chain has nothing left to run
  bool hasNextPoint(ChainCursor& c);    // skips finished points; false at the chain's end
  ChainCursor* shallowestIdleChain(std::vector<ChainCursor>& chains);
  void pointEnded(ChainCursor& c, int code);
  void report(const std::string& what);
  double seconds(int point) const {
    return point < int(o_.pointSeconds.size()) ? o_.pointSeconds[point] : 0;
  }

  const SweepPlan& plan_;
  const SweepRunOptions& o_;
  SweepOutcome out_;
  int running_ = 0, total_ = 0;
  double predictedLeft_ = 0, predictedDone_ = 0, measuredDone_ = 0;
};

bool SweepRunner::hasNextPoint(ChainCursor& c) {
  const std::vector<int>& chain = plan_.chains[c.chain];
  for (; c.next < chain.size(); ++c.next) {
    const PointState s = pointStatus(o_.dir, plan_.points[chain[c.next]]).state;
    if (s != PointState::Done && !(s == PointState::Failed && !o_.retryFailed)) return true;
  }
  return false;
}

// Breadth first: the idle chain whose next point is highest in J among the chains' next
// points, so a sweep stopped at any time holds the whole plane down to some J.
ChainCursor* SweepRunner::shallowestIdleChain(std::vector<ChainCursor>& chains) {
  ChainCursor* best = nullptr;
  for (ChainCursor& c : chains)
    if (c.pid < 0 && hasNextPoint(c) && (!best || c.next < best->next)) best = &c;
  return best;
}

bool SweepRunner::startNextPoint(ChainCursor& c) {
  const std::vector<int>& chain = plan_.chains[c.chain];
  for (; c.next < chain.size(); ++c.next) {
    const SweepPoint& p = plan_.points[chain[c.next]];
    const PointStatus st = pointStatus(o_.dir, p);
    if (st.state == PointState::Done) continue;
    if (st.state == PointState::Failed && !o_.retryFailed) continue;
    const std::string dir = pointFolder(o_.dir, p);
    fs::create_directories(dir);
    clearFailed(o_.dir, p);
    std::vector<std::string> args;
    if (st.state == PointState::Resumable) {
      args = pointResumeArguments(dir, o_.threads);
    } else {
      std::string from;
      if (const int prev = plan_.warmStart ? plan_.previousInChain(p) : -1; prev >= 0)
        if (pointStatus(o_.dir, plan_.points[prev]).state == PointState::Done)
          from = pointFolder(o_.dir, plan_.points[prev]);
      nlohmann::json record = pointRecord(plan_, p);
      record["warm_start_from"] =
          from.empty() ? nlohmann::json(nullptr) : nlohmann::json(fs::path(from).filename());
      writeFileAtomically(dir + "/sweep_point.json", record.dump(2) + "\n");
      args = pointRunArguments(plan_, p, dir, from, o_.threads);
    }
    c.point = p.index;
    c.started = Clock::now();
    c.pid = startChild(o_.executable, args, dir + "/run.log");
    ++running_;
    report(p.name + (st.state == PointState::Resumable ? " resumed" : " started"));
    ++c.next;
    return true;
  }
  return false;
}

void SweepRunner::pointEnded(ChainCursor& c, int code) {
  --running_;
  const SweepPoint& p = plan_.points[c.point];
  const double took = std::chrono::duration<double>(Clock::now() - c.started).count();
  c.pid = -1;
  if (stopSignal()) return;  // interrupted: the point keeps its checkpoint and resumes
  predictedLeft_ -= seconds(p.index);
  if (code == 0 && pointStatus(o_.dir, p).state == PointState::Done) {
    ++out_.done;
    predictedDone_ += seconds(p.index);
    measuredDone_ += took;
    report(p.name + " done in " + formatDuration(took));
    return;
  }
  const std::string why = lastWords(pointFolder(o_.dir, p) + "/run.log");
  markFailed(o_.dir, p, code, why);
  ++out_.failed;
  report(p.name + " FAILED (exit " + std::to_string(code) + "): " + why);
}

void SweepRunner::report(const std::string& what) {
  if (o_.quiet) return;
  std::string eta;
  if (predictedLeft_ > 0) {
    const double scale = predictedDone_ > 0 ? measuredDone_ / predictedDone_ : 1.0;
    eta = ", ETA " + formatDuration(scale * predictedLeft_ / std::max(1, o_.jobs));
  }
  std::fprintf(stderr, "shearlab sweep: %s  [%d/%d done, %d running, %d failed%s]\n", what.c_str(),
               out_.done, total_, running_, out_.failed, eta.c_str());
}

SweepOutcome SweepRunner::run() {
  std::vector<ChainCursor> chains;
  for (size_t k = 0; k < plan_.chains.size(); ++k)
    if (o_.chains.empty() ||
        std::find(o_.chains.begin(), o_.chains.end(), int(k)) != o_.chains.end()) {
      ChainCursor c;
      c.chain = static_cast<int>(k);
      chains.push_back(c);
    }
  for (const ChainCursor& c : chains)
    for (int i : plan_.chains[c.chain]) {
      ++total_;
      const PointState s = pointStatus(o_.dir, plan_.points[i]).state;
      if (s == PointState::Done) ++out_.done;
      if (s == PointState::Failed && !o_.retryFailed) ++out_.failed;
      if (s != PointState::Done && !(s == PointState::Failed && !o_.retryFailed))
        predictedLeft_ += seconds(i);
    }
  if (!o_.quiet)
    std::fprintf(stderr, "shearlab sweep: %d points in %zu chains, %d done, %d failed before\n",
                 total_, chains.size(), out_.done, out_.failed);
  installStopHandlers();
  for (;;) {
    while (!stopSignal() && running_ < std::max(1, o_.jobs)) {
      ChainCursor* c = shallowestIdleChain(chains);
      if (!c || !startNextPoint(*c)) break;
    }
    if (running_ == 0) break;
    if (const int sig = stopSignal(); sig && !out_.stopSignal) {
      out_.stopSignal = sig;
      for (const ChainCursor& c : chains)
        if (c.pid > 0) kill(c.pid, sig);  // each run checkpoints and exits
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    for (ChainCursor& c : chains)
      if (c.pid == pid) {
        pointEnded(c, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
        break;
      }
  }
  return out_;
}

}  // namespace

SweepOutcome runSweepHere(const SweepPlan& plan, const SweepRunOptions& options) {
  return SweepRunner(plan, options).run();
}

}  // namespace shearlab
