// Running a scene step by step under every check the hard cases share: the guards (finite
// state, bounded overlaps, walls, explicit stability), the exact power identity
// P_ext = D_visc + D_cont at every step, and a brute-force search for touching pairs the
// neighbour list might have missed.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "engine/run/guards.h"
#include "test_support.h"

namespace shearlab::testing {

// Relative tolerance of the per-step identity: the sums are over a few hundred terms of
// either sign: measured up to 2e-13 (J = 1), as in tests/test_energy.cc.
inline constexpr double kIdentityTolerance = 1e-11;

struct CheckedRun {
  int64_t steps = 0;
  double identityError = 0;          // largest |P_ext - D_visc - D_cont| / scale over the steps
  double overlapMax = 0;             // largest h/D over the samples
  double dtLambdaMax = 0;            // largest dt lambda_max over the samples
  double nonAffineStep = 0;          // largest |V - V^a| dt of a free disk, in D
  int64_t missedContacts = 0;        // touching pairs absent from the neighbour list
  std::optional<std::string> guard;  // the first guard diagnosis, if any
};

// Touching pairs (by id) that the neighbour list does not hold.
inline int64_t missedContacts(const Simulation& sim) {
  const State& s = sim.state();
  const NeighborList& nl = sim.neighbors();
  std::set<std::pair<int32_t, int32_t>> listed;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int32_t a = s.p.id[i], b = s.p.id[nl.pairs[k].partner];
      listed.insert({std::min(a, b), std::max(a, b)});
    }
  int64_t missed = 0;
  for (const auto& [i, j] : bruteForcePairs(s, 0.0)) {
    const int32_t a = s.p.id[i], b = s.p.id[j];
    missed += listed.count({std::min(a, b), std::max(a, b)}) == 0;
  }
  return missed;
}

inline double largestNonAffineStep(const Simulation& sim) {
  const State& s = sim.state();
  double worst = 0;
  for (size_t i = 0; i < s.p.size(); ++i) {
    if (!s.p.isFree(i)) continue;
    const double ux = s.p.vx[i] - sim.scene().gammaDot() * (s.p.y[i] - s.walls.yBottom);
    worst = std::max(worst, std::hypot(ux, s.p.vy[i]) * sim.dt());
  }
  return worst;
}

// Advances up to `steps` shear steps as the CLI does (guards each step and each sample), with
// the identity at every step and the brute-force contact search at every sample.
inline CheckedRun runChecked(Simulation& sim, int64_t steps) {
  CheckedRun r;
  for (; r.steps < steps && !sim.done(); ++r.steps) {
    sim.step();
    if ((r.guard = checkStep(sim))) return r;
    const StepRecord& st = sim.lastStep();
    const double cont = sim.lastStepContactPower().total();
    const double scale = std::abs(st.P_ext) + std::abs(st.D_visc) + std::abs(cont) + 1e-300;
    r.identityError = std::max(r.identityError, std::abs(st.P_ext - st.D_visc - cont) / scale);
    r.nonAffineStep = std::max(r.nonAffineStep, largestNonAffineStep(sim));
    if (!sim.sampleDue()) continue;
    const Sample& s = sim.takeSample();
    r.overlapMax = std::max(r.overlapMax, s.overlap_max);
    r.dtLambdaMax = std::max(r.dtLambdaMax, explicitStability(sim).dtLambda);
    r.missedContacts += missedContacts(sim);
    if ((r.guard = checkState(sim))) return r;
  }
  return r;
}

// Everything a healthy run must show.
inline void expectHealthy(const CheckedRun& r, double overlapBound) {
  EXPECT_FALSE(r.guard) << *r.guard;
  EXPECT_LT(r.identityError, kIdentityTolerance) << "P_ext = D_visc + D_cont at every step";
  EXPECT_LT(r.overlapMax, overlapBound) << "largest overlap h/D";
  EXPECT_LT(r.dtLambdaMax, 2.0) << "explicit step linearly stable";
  EXPECT_EQ(r.missedContacts, 0) << "touching pairs missing from the neighbour list";
}

}  // namespace shearlab::testing
