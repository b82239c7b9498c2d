// Same seed, same result: bit for bit on one thread, and (by construction: rows of the cell
// list are processed in a fixed order whatever the thread count) also on two. A saved and
// restored simulation continues exactly as the original, overdamped or inertial.
#include <gtest/gtest.h>

#include <cstring>

#include "test_support.h"

namespace shearlab {
namespace {

std::vector<char> stateBytes(const Simulation& sim) {
  BinaryWriter w;
  sim.save(w);
  return w.bytes();
}

bool sameSamples(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    const auto fa = a[k].fields(), fb = b[k].fields();
    for (size_t c = 0; c < fa.size(); ++c)
      if (std::memcmp(&fa[c].second, &fb[c].second, sizeof(double)) != 0) return false;
  }
  return true;
}

Scene scene() {
  Scene s = testing::quickScene(200, 0.5, 0.05, 0.4);
  s.preparation = Preparation::Sediment;  // the full protocol, RNG included
  return s;
}

TEST(Determinism, SameSeedGivesIdenticalRunsOnOneThread) {
  Simulation a(scene(), 1), b(scene(), 1);
  while (!a.done()) a.advance(1000);
  while (!b.done()) b.advance(1000);
  ASSERT_GT(a.samples().size(), 5u);
  EXPECT_TRUE(sameSamples(a.samples(), b.samples()));
  EXPECT_EQ(stateBytes(a), stateBytes(b));
}

TEST(Determinism, ThreadCountDoesNotChangeTheResult) {
  Simulation a(scene(), 1), b(scene(), 2);
  while (!a.done()) a.advance(1000);
  while (!b.done()) b.advance(1000);
  EXPECT_TRUE(sameSamples(a.samples(), b.samples()));
  EXPECT_EQ(stateBytes(a), stateBytes(b));
}

TEST(Determinism, DifferentSeedsGiveDifferentRuns) {
  Scene other = scene();
  other.seed = 99;
  Simulation a(scene(), 1), b(other, 1);
  a.advance(3000);
  b.advance(3000);
  EXPECT_NE(stateBytes(a), stateBytes(b));
}

// The inertial mode: its state (the half-step velocities) is the particles' own. Direct
// preparation: the sedimentation is the overdamped one, tested above.
Scene inertialScene() {
  Scene s = testing::quickScene(200, 0.5, 0.05, 0.4);
  s.integrator = IntegratorKind::Inertial;
  s.density = 50;
  s.restitution = 0.7;
  return s;
}

// The implicit step: no state of its own (its CG starts from the stored velocities, its contact
// states from the force pass's), so a restored run must continue exactly.
Scene implicitScene() {
  Scene s = testing::quickScene(200, 0.5, 0.05, 5.0);  // 1,270 steps: 254 per strain
  s.integrator = IntegratorKind::OverdampedImplicit;
  s.dt_factor = 2;
  return s;
}

TEST(Determinism, RestoredSimulationContinuesBitIdentically) {
  for (int shearSteps : {-1, 1000, 1001, 1002}) {  // during preparation, and during shear
    // 1001: the inertial scene, 1002: the implicit one, resumed in the shear.
    const Scene sc = shearSteps == 1001   ? inertialScene()
                     : shearSteps == 1002 ? implicitScene()
                                          : scene();
    Simulation a(sc, 1);
    if (shearSteps < 0) {
      a.advance(500);
      ASSERT_NE(a.phase(), Phase::Shear);
    } else {
      a.finishPreparation();
      a.advance(shearSteps);
      ASSERT_EQ(a.phase(), Phase::Shear);
    }
    const std::vector<char> saved = stateBytes(a);
    BinaryReader in(saved.data(), saved.size());
    auto b = Simulation::restore(sc, in, 2);
    while (!a.done()) a.advance(1000);
    while (!b->done()) b->advance(1000);
    EXPECT_TRUE(sameSamples(a.samples(), b->samples())) << "shear steps " << shearSteps;
    EXPECT_EQ(stateBytes(a), stateBytes(*b)) << "shear steps " << shearSteps;
  }
}

TEST(Determinism, CorruptStateIsRefusedNotTrusted) {
  Simulation a(scene(), 1);
  a.advance(100);
  std::vector<char> saved = stateBytes(a);
  // Truncated.
  for (size_t cut : {size_t{0}, size_t{7}, saved.size() / 2, saved.size() - 1}) {
    BinaryReader in(saved.data(), cut);
    EXPECT_THROW(Simulation::restore(scene(), in, 1), CheckpointError) << "cut at " << cut;
  }
}

// A state written by another version of the format is refused with both formats named, so a
// user knows which shearlab can continue it.
TEST(Determinism, StateOfAnotherFormatIsRefusedNamingBothFormats) {
  Simulation a(scene(), 1);
  a.advance(10);
  std::vector<char> saved = stateBytes(a);
  uint32_t current = 0;
  std::memcpy(&current, saved.data(), sizeof current);
  const uint32_t older = current - 2;  // current - 1 is converted (test_inertial.cc)
  std::memcpy(saved.data(), &older, sizeof older);
  BinaryReader in(saved.data(), saved.size());
  try {
    Simulation::restore(scene(), in, 1);
    ADD_FAILURE() << "a state of format " << older << " was accepted";
  } catch (const CheckpointError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("format " + std::to_string(older) + " (an older shearlab)"), std::string::npos)
        << m;
    EXPECT_NE(m.find("reads format " + std::to_string(current)), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace shearlab
