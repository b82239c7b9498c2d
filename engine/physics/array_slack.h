// Unused room after the end of the arrays the shear step streams through (the disks', the
// neighbour list's per-disk and per-pair ones), given at each neighbour rebuild. The hardware
// prefetchers run on past the end of an array a thread streams through, into the next block
// the allocator handed out: the start of another array. In a two-thread step that start
// belongs to the other thread, and each line pulled over has to go back (docs/benchmarks.md
// "Where the two threads' data meet"). Prefetchers stop at a 4 KB page, so a page of room
// keeps the arrays apart. Arrays restored from a checkpoint have none until the next rebuild.
#pragma once
#include <cstddef>
#include <vector>

namespace shearlab {

constexpr size_t kArraySlackBytes = 4096;

// Capacity for n elements and the slack; a no-op once the array has it.
template <typename T>
void reserveWithSlack(std::vector<T>& a, size_t n) {
  a.reserve(n + kArraySlackBytes / sizeof(T));
}

}  // namespace shearlab
