// The worker threads of the force pass and the integrator. OpenMP's libgomp spins at a
// barrier for up to 300,000 rounds before it sleeps, and its idle workers spin between
// regions, so on a machine shared with other work each barrier waited out a time slice: two
// threads beside other load ran a test 7-13x slower than with OMP_WAIT_POLICY=passive
// (docs/benchmarks.md "What limits two threads"). This team spins about 20 microseconds and
// then sleeps on a condition variable, whose wake-up the scheduler serves ahead of busy
// processes.
//
// Each calling thread owns its own team (thread_local), started at its first run on more than
// one thread, so two simulations stepping on two engine threads never share workers.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace shearlab {

// All `count` threads wait until each has arrived; reusable.
class SpinThenSleepBarrier {
 public:
  void reset(int count) { count_.store(count, std::memory_order_relaxed); }
  void wait();

 private:
  std::atomic<int> count_{1};
  std::atomic<int> arrived_{0};
  std::atomic<uint32_t> generation_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
};

class ThreadTeam {
 public:
  // body(t, T) on T = threads threads, the caller being t = 0; returns when all have finished.
  // Inside body, sync() waits for the whole team: every member must call it equally often.
  // A run inside a body takes one thread; a body that throws ends the process.
  static void run(int threads, const std::function<void(int t, int T)>& body);
  static void sync();

  // Member t's share of n items split evenly among T: contiguous, in order, covering [0, n).
  struct Share {
    int begin, end;
  };
  static Share share(int n, int t, int T) {
    return {static_cast<int>(static_cast<int64_t>(n) * t / T),
            static_cast<int>(static_cast<int64_t>(n) * (t + 1) / T)};
  }

  ~ThreadTeam();

 private:
  static ThreadTeam& mine();
  void resize(int threads);
  void work(int t);

  std::vector<std::thread> workers_;
  int size_ = 1;
  const std::function<void(int, int)>* body_ = nullptr;
  bool stop_ = false;
  SpinThenSleepBarrier start_, inner_, end_;
};

}  // namespace shearlab
