// How long one cache line takes to go from one core to the other and back: two threads pass
// a counter to and fro. Every step of the two-thread force pass moves a few hundred lines
// between the cores (the rows where the two chunks meet, the wall and row sums), so this
// round trip decides how far two threads fall short of twice one. On a virtual machine the
// two vCPUs may share a cache or not, and the host may change which between runs: run this
// beside BM_ShearStep to know which placement a figure had (docs/benchmarks.md). A figure of
// microseconds or more means both threads ran on one vCPU, by turns: not a latency.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace {

void BM_CoreToCoreRoundTrip(benchmark::State& state) {
  struct alignas(64) Line {  // the ball alone on its cache line
    std::atomic<int64_t> value{0};
  };
  Line line;
  std::atomic<int64_t>& ball = line.value;
  std::atomic<bool> stop{false};
  std::thread partner([&] {  // returns each odd value as the next even one
    for (int64_t seen = 1; !stop.load(std::memory_order_relaxed); seen += 2) {
      while (ball.load(std::memory_order_acquire) != seen)
        if (stop.load(std::memory_order_relaxed)) return;
      ball.store(seen + 1, std::memory_order_release);
    }
  });
  int64_t mine = 0;
  for (auto _ : state) {
    ball.store(mine + 1, std::memory_order_release);
    while (ball.load(std::memory_order_acquire) != mine + 2) {
    }
    mine += 2;
  }
  stop.store(true);
  partner.join();
}
BENCHMARK(BM_CoreToCoreRoundTrip)->UseRealTime()->Unit(benchmark::kNanosecond);

}  // namespace
