#include "estimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/io/preset.h"
#include "engine/io/schedule.h"
#include "engine/physics/prepare.h"
#include "engine/physics/simulation.h"

namespace shearlab {
namespace {

constexpr int64_t kCalibrationDisks = 400;
constexpr int64_t kImplicitCalibrationDisks = 1000;
constexpr int64_t kGrainsPerThread = 3000;  // below this a second thread does not pay

std::string withCommas(int64_t n) {
  std::string digits = std::to_string(n), out;
  for (size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

std::string duration(double s) {
  char buf[64];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0f s", std::max(1.0, s));
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%.0f min %.0f s", std::floor(s / 60), std::fmod(s, 60));
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

// A schedule's edits of J, Delta or dt_factor change the steps per strain stage by stage.
int64_t shearStepsWithSchedule(const Scene& s) {
  const std::vector<ScheduledEdit> edits = parseSchedule(s);
  if (edits.empty()) return s.shearSteps();
  Scene stage = s;
  stage.schedule.clear();
  double from = 0, steps = 0;
  for (const ScheduledEdit& e : edits) {
    steps += (e.strain - from) * double(stage.stepsPerStrain());
    from = e.strain;
    const std::string name = stage.name;
    stage = sceneFromJson(nlohmann::json{{e.field, e.value}}, "schedule", stage);
    stage.name = name;
  }
  steps += (s.strain - from) * double(stage.stepsPerStrain());
  return std::llround(steps);
}

}  // namespace

int64_t expectedPreparationSteps(const Scene& s) {
  if (s.preparation == Preparation::Sediment) return 0;  // not modelled: the pile's own count
  return s.N <= 1500 ? 700 : 1450;
}

CostEstimate estimateCost(const Scene& s, double rateOneThread, int threads) {
  CostEstimate e;
  e.prepSteps = expectedPreparationSteps(s);
  e.shearSteps = shearStepsWithSchedule(s);
  // Wall grains: two strips of wall_thickness diameters over the box width (none in a
  // Lees-Edwards box).
  e.grains = double(s.N);
  if (s.boundary == BoundaryKind::Walls) e.grains += 2.0 * s.wall_thickness * boxWidth(s) / 0.85;
  e.threads = std::max(1, threads);
  const double perThread = e.grains / e.threads;
  const double speedup = perThread >= kGrainsPerThread ? 1 + 0.6 * (e.threads - 1) : 1.0;
  e.particleStepsPerSecond = rateOneThread * speedup;
  e.wallSeconds = double(e.prepSteps + e.shearSteps) * e.grains / e.particleStepsPerSecond;
  e.memoryBytes = estimatedMemoryBytes(s);
  return e;
}

int64_t calibrationDisks(const Scene& s) {
  // An implicit step's solve takes more iterations in a larger packing, and an adaptive step's
  // substeps follow the packing's stiffest mode: calibrate both larger (and longer, below).
  const bool variable = s.implicit() || s.adaptive_dt;
  return std::min<int64_t>(s.N, variable ? kImplicitCalibrationDisks : kCalibrationDisks);
}

double measureRateOneThread(const Scene& s, double calibrationSeconds) {
  Scene small = s;
  const bool variable = s.implicit() || s.adaptive_dt;
  small.N = calibrationDisks(s);
  small.Lx = 0;        // the box follows the disks
  small.strain = 1e6;  // never ends while timed
  small.until_steady = false;
  small.schedule.clear();
  small.rigidity_every = s.rigidity_every;
  // An implicit step's cost varies from step to step with its contact-state rounds, an
  // adaptive one's with its substeps: a longer sample (a 0.3 s one put 1,000 disks at J = 1e-4
  // anywhere between -30% and +20%).
  if (variable) calibrationSeconds = std::max(calibrationSeconds, 1.0);
  Simulation sim(small, 1);
  sim.finishPreparation();
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  int64_t steps = 0;
  double seconds = 0;
  do {
    for (int k = 0; k < 50; ++k) {
      sim.step();
      if (sim.sampleDue()) sim.takeSample();
    }
    steps += 50;
    seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (seconds < calibrationSeconds);
  return double(steps) * double(sim.state().p.size()) / seconds;
}

std::string rateClass(const Scene& s) {
  if (s.implicit() || s.adaptive_dt) {
    Scene physics = s;  // what a sweep varies beside the physics does not change the rate
    physics.seed = Scene{}.seed, physics.strain = Scene{}.strain;
    physics.until_steady = Scene{}.until_steady;
    return "scene " + sceneHash(physics);
  }
  return "step " + std::to_string(static_cast<int>(s.integrator)) + " friction " +
         std::to_string(s.mu_p > 0) + " boundary " + std::to_string(static_cast<int>(s.boundary));
}

std::string describeCost(const CostEstimate& e) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s steps (%s preparation + %s shear) of %.0f grains, about %s on %d thread%s "
                "at %.2g particle-steps/s, %.1f MB",
                withCommas(e.prepSteps + e.shearSteps).c_str(), withCommas(e.prepSteps).c_str(),
                withCommas(e.shearSteps).c_str(), e.grains, duration(e.wallSeconds).c_str(),
                e.threads, e.threads == 1 ? "" : "s", e.particleStepsPerSecond,
                e.memoryBytes / 1e6);
  return buf;
}

}  // namespace shearlab
