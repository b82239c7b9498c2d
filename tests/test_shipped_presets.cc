// Every shipped preset gets through preparation and its first strains under the guards the
// CLI applies (finite state, bounded overlaps, walls, stability). The start of shear is where
// a preset goes wrong if it does: the prepared pile must dilate before it flows (rolling.json
// once tripped the overlap guard at strain 0.3; docs/reliability.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/preset.h"
#include "engine/physics/simulation.h"
#include "engine/run/guards.h"
#include "engine/run/sweep_plan.h"
#include "sanitizer_build.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
const std::string kPresets = std::string(SHEARLAB_SOURCE_DIR) + "/presets";
// Each preset runs to its end if that costs under kFullRunBudget particle-steps (the demo),
// otherwise its first strain: past the start-up peak of overlaps (0.5 at mu_p = 10).
constexpr double kStrainChecked = 1.0;
constexpr double kFullRunBudget = 3e8;

std::vector<std::string> shippedPresets() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kPresets))
    if (e.path().extension() == ".json" && !isSweepFile(e.path().string()))
      names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class ShippedPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedPreset, PreparesAndShearsItsFirstStrainsWithinTheGuards) {
#if defined(SHEARLAB_UNDER_ASAN)
  GTEST_SKIP() << "minutes of stepping under AddressSanitizer; the Release suite runs it";
#endif
  Scene scene = loadPreset(kPresets + "/" + GetParam() + ".json");
  const double perStrain = static_cast<double>(scene.N) / (scene.gammaDot() * scene.dt());
  if (perStrain * scene.strain > kFullRunBudget)
    scene.strain = std::min(scene.strain, kStrainChecked);
  Simulation sim(scene, 1);
  double overlapMax = 0;
  int64_t samples = 0;
  while (!sim.done()) {
    sim.step();
    if (auto bad = checkStep(sim)) FAIL() << GetParam() << ": " << *bad;
    if (!sim.sampleDue()) continue;
    const Sample& s = sim.takeSample();
    overlapMax = std::max(overlapMax, s.overlap_max);
    ++samples;
    if (auto bad = checkState(sim)) FAIL() << GetParam() << ": " << *bad;
  }
  EXPECT_GT(samples, 0);
  // No free disk got out through a wall: none beyond the outermost grain of either wall (a
  // one-grain wall strip has holes that disks squeeze through; docs/reliability.md). A
  // Lees-Edwards box has no walls.
  if (scene.boundary == BoundaryKind::Walls) {
    const Particles& p = sim.state().p;
    const auto top = p.heightRange(Kind::TopWall), bottom = p.heightRange(Kind::BottomWall);
    ASSERT_TRUE(top && bottom) << "both walls have grains";
    int escaped = 0;
    for (size_t i = 0; i < p.size(); ++i)
      escaped += p.isFree(i) && (p.y[i] > top->second || p.y[i] < bottom->first);
    EXPECT_EQ(escaped, 0) << GetParam() << ": free disks beyond the outermost wall grains";
  }
  EXPECT_TRUE(sim.warnings().empty()) << GetParam() << ": " << sim.warnings().front();
  // The guard's bound is the preset's own; a preset that needs to raise it says why.
  EXPECT_LT(overlapMax, scene.max_overlap);
  RecordProperty("overlap_max", std::to_string(overlapMax));
}

INSTANTIATE_TEST_SUITE_P(Every, ShippedPreset, ::testing::ValuesIn(shippedPresets()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace_if(
                               name.begin(), name.end(), [](char c) { return !std::isalnum(c); },
                               '_');
                           return name;
                         });

}  // namespace
}  // namespace shearlab
