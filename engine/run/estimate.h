// What a run will cost before it starts: steps (preparation and shear), wall time on this
// machine and memory. The rate is measured here and now on a small copy of the scene (same
// physics, at most kCalibrationDisks disks), because the cost per particle-step hardly depends
// on N (docs/benchmarks.md) but depends a lot on the machine and its load.
#pragma once
#include <cstdint>
#include <string>

#include "engine/scene/scene.h"

namespace shearlab {

struct CostEstimate {
  int64_t prepSteps = 0, shearSteps = 0;  // shear: stage by stage under a schedule
  double grains = 0;                      // free disks and wall grains
  double particleStepsPerSecond = 0;      // on `threads` threads
  int threads = 1;
  double wallSeconds = 0;
  double memoryBytes = 0;
};

// Preparation steps of the default start: 700 at 400 and 1,000 disks, 1,300-1,600 from 4,000
// to 50,000 (docs/benchmarks.md, "Preparation cost against N"): 700 up to 1,500 disks, else
// 1,450 (the measurements do not rise with N beyond that).
int64_t expectedPreparationSteps(const Scene& s);

// The arithmetic, for a given rate (particle-steps per second on one thread) and threads:
// the speed-up of t threads is taken as 1 + 0.6 (t - 1) for N >= 3,000 grains per thread, else
// no speed-up (the measured 1.46x at 4,000 disks on 2 threads, and the default thread choice).
CostEstimate estimateCost(const Scene& s, double rateOneThread, int threads);
// Measures the rate on this machine: a copy of `s` with at most 400 disks (1,000 and at least
// 1 s for an implicit scene, whose solve grows with the packing), prepared, then
// timed over `calibrationSeconds` of shear steps.
double measureRateOneThread(const Scene& s, double calibrationSeconds = 0.3);
// How many disks that copy has.
int64_t calibrationDisks(const Scene& s);

// Scenes of one class share a measured rate (particle-steps per second): a fixed explicit or
// inertial step's cost per particle-step depends mostly on its integrator, friction and
// boundary (J, dt and N change it by tens of percent: neighbour-list rebuilds, caches); an
// implicit or adaptive step's on nearly every field (its solves and substeps follow the flow),
// so each such scene is a class of its own, up to its seed and length.
std::string rateClass(const Scene& s);

// "1,234,567 steps (700 preparation + 1,233,867 shear), about 3 min 20 s on 1 thread at
// 2.1e7 particle-steps/s, 45 MB".
std::string describeCost(const CostEstimate& e);

}  // namespace shearlab
