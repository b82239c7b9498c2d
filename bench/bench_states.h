// Sheared dense states for benchmarks, prepared once per (N, mu_p) and reused: direct
// placement at phi = 0.8 between rough walls, overlaps relaxed, then sheared a little.
#pragma once
#include <cstdint>
#include <memory>

#include "engine/physics/simulation.h"

namespace shearlab::bench {

// aspect = L_x / H: 1 for square boxes; N / 1000 keeps the gap of N = 1000 (same wall fraction
// and local structure at every N, so the per-particle cost shows cache effects only).
Scene benchScene(int64_t N, double mu, double aspect = 1.0);
// A copy of the prepared, sheared state for (N, mu, aspect), running on `threads` threads.
std::unique_ptr<Simulation> shearedState(int64_t N, double mu, int threads, double aspect = 1.0);
// The same scene in a Lees-Edwards box (boundary "lees_edwards"), prepared and sheared alike.
std::unique_ptr<Simulation> shearedBulkState(int64_t N, double mu, int threads);
// A prepared state restored into another scene (modules switched on or off on the very same
// configuration), e.g. into an inertial one.
std::unique_ptr<Simulation> restoredAs(const Simulation& prepared, const Scene& scene, int threads);

}  // namespace shearlab::bench
