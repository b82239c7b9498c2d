// The start-up across the study's plane: every corner of (mu_p, J, N, size distribution)
// prepares and shears its first strains under the default guards (max_overlap 0.1 D, walls,
// stability), with no per-scene setting. At J = 1e-5 a strain costs 2.6e7 steps, so there the
// start of shear (a few thousand steps) is what is checked; that is where overlaps peak if
// they do.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <sstream>
#include <string>

#include "engine/physics/prepare.h"
#include "engine/physics/simulation.h"
#include "engine/run/guards.h"
#include "sanitizer_build.h"

namespace shearlab {
namespace {

struct Corner {
  int64_t N;
  double mu_p, J;
  SizeDistribution sizes;
  double strain;     // checked shear strain ...
  int64_t maxSteps;  // ... or this many shear steps, whichever comes first
};

std::string nameOf(const Corner& c) {
  std::ostringstream m;
  m << "N" << c.N << "_mu" << c.mu_p << "_J" << c.J
    << (c.sizes == SizeDistribution::Bidisperse ? "_bidisperse" : "_uniform");
  std::string s = m.str();
  std::replace(s.begin(), s.end(), '.', 'p');
  std::replace(s.begin(), s.end(), '-', 'm');
  return s;
}

class StartUp : public ::testing::TestWithParam<Corner> {};

TEST_P(StartUp, PreparesAndShearsWithinTheDefaultGuards) {
  const Corner c = GetParam();
#if defined(SHEARLAB_UNDER_ASAN)
  if (c.N > 1000) GTEST_SKIP() << "20,000 disks under AddressSanitizer; the Release suite runs it";
#endif
  Scene s;  // defaults: direct preparation, pre-shear, 2 D walls, max_overlap 0.1
  s.name = "startup";
  s.N = c.N;
  s.mu_p = c.mu_p;
  s.J = c.J;
  s.size_distribution = c.sizes;
  s.strain = c.strain;
  // At least a few samples within the checked steps.
  s.sample_every = std::min({0.05, c.strain / 4, c.maxSteps * s.gammaDot() * s.dt() / 4});
  s.transient_block = s.error_block = 2 * s.sample_every;
  ASSERT_EQ(s.max_overlap, 0.1) << "the rigid limit is not a knob of this test";
  Simulation sim(s, 1);
  sim.finishPreparation();
  ASSERT_LE(sim.prepSteps(), 100000) << "preparation must not grow with N";
  double overlapMax = 0;
  int64_t steps = 0;
  while (!sim.done() && steps++ < c.maxSteps) {
    sim.step();
    if (auto bad = checkStep(sim)) FAIL() << nameOf(c) << ": " << *bad;
    if (!sim.sampleDue()) continue;
    const Sample& smp = sim.takeSample();
    overlapMax = std::max(overlapMax, smp.overlap_max);
    if (auto bad = checkState(sim)) FAIL() << nameOf(c) << ": " << *bad;
  }
  ASSERT_FALSE(sim.samples().empty());
  EXPECT_LT(overlapMax, s.max_overlap);
  // The gap stays within a factor of 1.5 of what N disks at the estimated flow phi fill.
  const double H = sim.samples().back().H;
  const double expected = static_cast<double>(s.N) * expectedDiskArea(s) /
                          (estimatedFlowPhi(s.J, s.mu_p) * sim.state().Lx);
  EXPECT_GT(H, expected / 1.5);
  EXPECT_LT(H, expected * 1.5 + 6);
}

INSTANTIATE_TEST_SUITE_P(
    Corners, StartUp,
    ::testing::Values(Corner{100, 0.0, 0.1, SizeDistribution::Uniform, 3.0, 100000},
                      Corner{100, 10.0, 0.1, SizeDistribution::Uniform, 3.0, 100000},
                      Corner{100, 10.0, 0.1, SizeDistribution::Bidisperse, 3.0, 100000},
                      Corner{100, 0.0, 1e-5, SizeDistribution::Bidisperse, 1.0, 20000},
                      Corner{100, 10.0, 1e-5, SizeDistribution::Uniform, 1.0, 20000},
                      Corner{1000, 1.0, 0.03, SizeDistribution::Uniform, 1.5, 100000},
                      Corner{1000, 10.0, 0.01, SizeDistribution::Bidisperse, 1.0, 100000},
                      Corner{20000, 10.0, 0.1, SizeDistribution::Uniform, 0.5, 100000},
                      Corner{20000, 0.0, 1e-5, SizeDistribution::Bidisperse, 1.0, 3000}),
    [](const ::testing::TestParamInfo<Corner>& info) { return nameOf(info.param); });

}  // namespace
}  // namespace shearlab
