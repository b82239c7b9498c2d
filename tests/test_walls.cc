// Rough walls at imposed shear rate and pressure: the top wall holds the pressure, its drag
// obeys its equation of motion exactly, and the results do not depend on that drag.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/steady_state.h"
#include "test_support.h"

namespace shearlab {
namespace {

TEST(Walls, TopWallHoldsTheImposedPressure) {
  // Once the start-up dilation is over, the grains push the top wall with the imposed p.
  // (During dilation the wall's drag adds eta_w dH/dt / L_x, see the next test.) At large J
  // the dilation is slow (the grains' drag resists it), so this runs at J = 0.01. 200 disks'
  // wall pressures scatter by +-25% over 2-strain blocks: the second half spans 6 strains.
  Scene sc = testing::quickScene(200, 0.5, 0.01, 12.0);
  Simulation sim(sc);
  while (!sim.done()) sim.advance(10000);
  const auto& samples = sim.samples();
  const size_t first = samples.size() / 2;
  double pTop = 0, pBottom = 0;
  for (size_t k = first; k < samples.size(); ++k)
    pTop += samples[k].p, pBottom += samples[k].p_bottom;
  const double n = static_cast<double>(samples.size() - first);
  EXPECT_NEAR(pTop / n, kPressure, 0.05) << "top wall, 5% tolerance";
  EXPECT_NEAR(pBottom / n, kPressure, 0.1) << "bottom wall, 10% tolerance";
}

TEST(Walls, WallForceObeysTheWallEquationOfMotion) {
  Scene sc = testing::quickScene(200, 0.5, 0.05, 1.0);
  sc.preshear_strain = 0;  // the model's wall; the pre-shear barostat has its own equation
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(500);
  const double y0 = sim.state().walls.yTop;
  double impulse = 0;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    impulse += (sim.lastStep().walls.topY - kPressure * sim.state().Lx) * sim.dt();
  }
  const double dy = sim.state().walls.yTop - y0;
  EXPECT_NEAR(impulse / sim.state().walls.drag, dy, 1e-9 * (1 + std::abs(dy)));
}

TEST(Walls, ResultsDoNotDependOnTheTopWallDrag) {
  // From one steadily sheared state, continue 8 strains with the default drag, 10x and 0.1x:
  // mu and phi agree within 3 combined standard errors (blocks of 1 strain). Frictionless at
  // J = 0.05 reaches its steady state quickly, which keeps this test short.
  Scene base = testing::quickScene(300, 0.0, 0.05, 12.0);
  Simulation sim(base);
  while (!sim.done()) sim.advance(10000);
  BinaryWriter saved;
  sim.save(saved);
  auto branch = [&](double drag) {
    Scene sc = base;
    sc.wall_drag = drag;
    sc.strain = base.strain + 8.0;
    BinaryReader in(saved.bytes().data(), saved.bytes().size());
    auto s = Simulation::restore(base, in, 1);
    s->changeParameters(sc);
    while (!s->done()) s->advance(10000);
    EXPECT_NEAR(s->state().walls.drag, drag * sim.state().walls.drag, 1e-9 * drag);
    return estimateWindow(s->samples(), base.strain, 1.0);
  };
  const SteadyState ref = branch(1.0);
  for (double drag : {10.0, 0.1}) {
    const SteadyState other = branch(drag);
    for (const char* name : {"mu", "phi"}) {
      const Estimate a = ref.values.at(name), b = other.values.at(name);
      EXPECT_NEAR(b.mean, a.mean, 3 * std::hypot(a.error, b.error))
          << name << " at wall_drag " << drag;
    }
  }
}

}  // namespace
}  // namespace shearlab
