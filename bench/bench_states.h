// Sheared dense states for benchmarks, prepared once per (N, mu_p) and reused: direct
// placement at phi = 0.8 between rough walls, overlaps relaxed, then sheared a little.
#pragma once
#include <cstdint>
#include <memory>

#include "engine/simulation.h"

namespace shearlab::bench {

Scene benchScene(int64_t N, double mu);
// A copy of the prepared, sheared state for (N, mu), running on `threads` threads.
std::unique_ptr<Simulation> shearedState(int64_t N, double mu, int threads);

}  // namespace shearlab::bench
