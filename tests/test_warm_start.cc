// Warm starts: a run continued from another run's state at a nearby J reaches its steady state
// sooner than one sheared from the study's sedimented pile.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/analysis/steady_state.h"
#include "sanitizer_build.h"
#include "test_support.h"

namespace shearlab {
namespace {

Scene scene(double J, double strain) {
  Scene s = testing::quickScene(300, 0.5, J, strain);
  s.transient_block = 1.0;
  s.error_block = 0.5;
  return s;
}

TEST(WarmStart, ReachesTheSteadyStateSoonerThanAFreshStart) {
#if defined(SHEARLAB_UNDER_ASAN)
  GTEST_SKIP() << "tens of strains under AddressSanitizer; the Release suite runs it";
#endif
  // The source: 8 strains sheared at J = 0.02. Then J = 0.03 from it, and from the pile.
  Simulation source(scene(0.02, 8.0));
  while (!source.done()) source.advance(100000);
  SteadyCriteria c;
  c.transientBlock = 1.0;
  c.errorBlock = 0.5;
  Simulation warm(scene(0.03, 12.0), source.state());
  Scene pile = scene(0.03, 12.0);
  pile.preparation = Preparation::Sediment;
  Simulation fresh(pile);
  for (Simulation* sim : {&warm, &fresh})
    while (!sim->done()) sim->advance(100000);
  const double tWarm = strainWhenFirstSteady(warm.samples(), c),
               tFresh = strainWhenFirstSteady(fresh.samples(), c);
  std::printf("time to steady at J = 0.03: warm start %g, from the pile %g strain\n", tWarm,
              tFresh);
  EXPECT_LT(tWarm, tFresh);
}

TEST(WarmStart, RefusesAStateWithAnotherNumberOfDisks) {
  Simulation source(testing::quickScene(150, 0.5, 0.05, 0.2));
  source.finishPreparation();
  EXPECT_THROW(Simulation(testing::quickScene(200, 0.5, 0.05, 0.2), source.state()),
               std::invalid_argument);
}

}  // namespace
}  // namespace shearlab
