#include "engine/physics/thread_team.h"

#include <chrono>

namespace shearlab {

namespace {
// The team whose region this thread is running (its own, or the one it works for).
thread_local ThreadTeam* inRegion = nullptr;
// Whether this thread is inside a body: a run there takes one thread (as OpenMP does with
// nesting off), since its own team, or the one it works for, is busy.
thread_local bool inBody = false;

// A body that throws ends the process, as on OpenMP: it would leave the team's barriers
// waiting for a member that left.
void invoke(const std::function<void(int, int)>& body, int t, int T) noexcept {
  const bool outer = inBody;
  inBody = true;
  body(t, T);
  inBody = outer;
}
// Spin, then sleep; never sched_yield: beside three busy processes a spin that yielded made a
// two-thread step at N = 4,000 take 5-8 ms (each yield handed the core to a busy process for
// its time slice), a spin that sleeps 0.27 ms, one thread 0.19 ms (docs/benchmarks.md).
constexpr auto kSpin = std::chrono::microseconds(20);

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}
}  // namespace

void SpinThenSleepBarrier::wait() {
  const uint32_t generation = generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
    arrived_.store(0, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    return;
  }
  auto passed = [&] { return generation_.load(std::memory_order_acquire) != generation; };
  const auto start = std::chrono::steady_clock::now();
  const auto until = start + kSpin;
  for (auto now = start; now < until; now = std::chrono::steady_clock::now()) {
    for (int k = 0; k < 32; ++k) {
      if (passed()) return;
      cpuRelax();
    }
  }
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait(lock, passed);
}

ThreadTeam& ThreadTeam::mine() {
  thread_local ThreadTeam team;
  return team;
}

ThreadTeam::~ThreadTeam() {
  resize(1);
}

void ThreadTeam::resize(int threads) {
  if (threads == size_) return;
  if (!workers_.empty()) {
    stop_ = true;
    start_.wait();
    for (std::thread& w : workers_) w.join();
    workers_.clear();
    stop_ = false;
  }
  size_ = threads;
  for (SpinThenSleepBarrier* b : {&start_, &inner_, &end_}) b->reset(threads);
  try {
    for (int t = 1; t < threads; ++t) workers_.emplace_back(&ThreadTeam::work, this, t);
  } catch (...) {  // no thread to be had: release those started, and stay one thread
    for (SpinThenSleepBarrier* b : {&start_, &inner_, &end_})
      b->reset(static_cast<int>(workers_.size()) + 1);
    size_ = static_cast<int>(workers_.size()) + 1;
    resize(1);
    throw;
  }
}

void ThreadTeam::work(int t) {
  inRegion = this;
  while (true) {
    start_.wait();
    if (stop_) return;
    invoke(*body_, t, size_);
    end_.wait();
  }
}

void ThreadTeam::run(int threads, const std::function<void(int, int)>& body) {
  if (threads <= 1 || inBody) {
    ThreadTeam* outer = inRegion;
    inRegion = nullptr;  // sync() on one thread waits for nobody
    invoke(body, 0, 1);
    inRegion = outer;
    return;
  }
  ThreadTeam& team = mine();
  team.resize(threads);
  team.body_ = &body;
  inRegion = &team;
  team.start_.wait();
  invoke(body, 0, threads);
  team.end_.wait();
  inRegion = nullptr;
}

void ThreadTeam::sync() {
  if (inRegion) inRegion->inner_.wait();
}

}  // namespace shearlab
