// The explicit overdamped step is stable at the default dt_factor: a small perturbation of a
// packing at rest decays. Far above the linear stability edge (about 1/z for z contacts per
// disk) the same perturbation grows: the test can tell the two apart.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/physics/integrators.h"
#include "engine/physics/rng.h"
#include "test_support.h"

namespace shearlab {
namespace {

// How a tiny random displacement of the free disks evolves: the rms difference between a
// perturbed and an unperturbed copy after `steps` steps, relative to the initial one.
double growth(const State& packing, const NeighborList& list, double dtFactor, int steps) {
  State a = packing, b = packing;
  NeighborList la = list, lb = list;
  Rng rng(1);
  for (size_t i = 0; i < b.p.size(); ++i)
    if (b.p.isFree(i)) b.p.x[i] += 1e-8 * rng.uniform(-1, 1), b.p.y[i] += 1e-8 * rng.uniform(-1, 1);
  auto distance = [&] {
    double d2 = 0;
    for (size_t i = 0; i < a.p.size(); ++i) {
      const double dx = a.p.x[i] - b.p.x[i], dy = a.p.y[i] - b.p.y[i];
      d2 += dx * dx + dy * dy;
    }
    return std::sqrt(d2);
  };
  Scene sc;
  StepInputs in;
  in.dt = dtFactor * kViscosity * kDragCoefficient / sc.kn();
  in.law = ContactLaw{sc.kn(), sc.kt(), 0.0};
  OverdampedExplicit integrator;
  const double first = distance();
  for (int k = 0; k < steps; ++k) {
    integrator.step(a, la, nullptr, in);  // walls held still: no boundary moves them
    integrator.step(b, lb, nullptr, in);
  }
  return distance() / first;
}

TEST(Stability, DefaultTimeStepDampsPerturbationsOfAPackingAtRest) {
  // A jammed frictionless packing between the walls, brought close to rest with small steps.
  Scene sc = testing::quickScene(200, 0.0, 0.05);
  sc.initial_phi = 0.86;  // above frictionless jamming (~0.84): a contact network at fixed gap
  Simulation sim(sc);
  sim.finishPreparation();
  State s = sim.state();
  NeighborList nl = sim.neighbors();
  StepInputs in;
  in.dt = 0.05 * kViscosity * kDragCoefficient / sc.kn();
  in.law = ContactLaw{sc.kn(), sc.kt(), 0.0};
  OverdampedExplicit integrator;
  for (int k = 0; k < 5000; ++k) integrator.step(s, nl, nullptr, in);

  const double atDefault = growth(s, nl, Scene{}.dt_factor, 400);
  EXPECT_LT(atDefault, 1.0) << "the default dt_factor must not amplify perturbations";
  const double farAbove = growth(s, nl, 1.0, 400);
  EXPECT_GT(farAbove, 100.0) << "dt_factor = 1 is beyond the linear stability edge";
  std::printf("growth over 400 steps: %g at dt_factor %g, %g at 1.0\n", atDefault,
              Scene{}.dt_factor, farAbove);
}

TEST(Stability, DefaultTimeStepKeepsAShearedPackingRigid) {
  // Overlaps stay in the rigid limit (mean of order Delta, max well below max_overlap) over a
  // sheared frictional run at the default dt_factor.
  Scene sc = testing::quickScene(200, 0.5, 0.02, 1.5);
  Simulation sim(sc);
  while (!sim.done()) sim.advance(5000);
  double worst = 0, mean = 0;
  for (const auto& x : sim.samples())
    worst = std::max(worst, x.overlap_max), mean += x.overlap_mean;
  mean /= static_cast<double>(sim.samples().size());
  EXPECT_LT(mean, 5 * sc.Delta);
  EXPECT_LT(worst, 0.5 * sc.max_overlap);
}

}  // namespace
}  // namespace shearlab
