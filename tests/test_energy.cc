// The power identities of docs/physics.md. Exactly at every step: sum over contacts of u . f
// equals sum over grains of V . F + omega tau, hence P_ext = D_visc + D_cont. On average:
// P_ext = D_visc + D_slid + D_roll within 2%, with a systematic part that shrinks with dt.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.h"

namespace shearlab {
namespace {

TEST(EnergyIdentity, ContactPowerEqualsBodyPowerAtEveryStep) {
  for (double mu : {0.0, 0.5}) {
    Simulation sim(testing::quickScene(150, mu, 0.05));
    sim.finishPreparation();
    sim.advance(200);
    for (int k = 0; k < 300; ++k) {
      sim.advance(1);
      const ContactPower c = sim.lastStepContactPower();  // -sum u . f
      const double body = testing::bodyPower(sim.state());
      const double scale = testing::bodyPowerMagnitude(sim.state()) + std::abs(c.normal) +
                           std::abs(c.sliding) + 1e-300;
      ASSERT_NEAR((c.total() + body) / scale, 0.0, 1e-11) << "mu_p " << mu << " step " << k;
      // P_ext = D_visc + D_cont, the step's own numbers.
      const StepRecord& r = sim.lastStep();
      const double pScale = std::abs(r.P_ext) + std::abs(r.D_visc) + std::abs(c.total());
      ASSERT_NEAR((r.P_ext - r.D_visc - c.total()) / pScale, 0.0, 1e-11) << "step " << k;
    }
  }
}

TEST(EnergyIdentity, LaggedContactPowerMatchesTheStoredOne) {
  // The force pass computes the previous step's contact power on the fly; it must be the same
  // number the stored contacts give right after that step.
  Simulation sim(testing::quickScene(150, 0.5, 0.05));
  sim.finishPreparation();
  sim.advance(100);
  for (int k = 0; k < 50; ++k) {
    const ContactPower before = sim.lastStepContactPower();
    sim.advance(1);
    const ContactPower lagged = sim.lastStep().previousContacts;
    EXPECT_NEAR(lagged.normal, before.normal, 1e-9 * (1 + std::abs(before.normal)));
    EXPECT_NEAR(lagged.sliding, before.sliding, 1e-9 * (1 + std::abs(before.sliding)));
    EXPECT_NEAR(lagged.rolling, before.rolling, 1e-9 * (1 + std::abs(before.rolling)));
  }
}

TEST(EnergyIdentity, SlidingContactsDissipate) {
  // -u_T f_T >= 0 on sliding contacts. The cap acts on the spring advanced with the previous
  // step's slip, so a contact whose slip reverses within one step may show a tiny negative
  // value for that step: allow them only as rare, small exceptions.
  Simulation sim(testing::quickScene(200, 0.3, 0.02));
  sim.finishPreparation();
  sim.advance(500);
  const State& s = sim.state();
  const NeighborList& nl = sim.neighbors();
  const double kt = sim.contactLaw().kt;
  size_t sliding = 0, negative = 0;
  double positivePower = 0, negativePower = 0;
  for (int step = 0; step < 200; ++step) {
    sim.advance(1);
    for (size_t i = 0; i + 1 < nl.start.size(); ++i)
      for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        if (nl.pairs[k].fn <= 0 || !nl.pairs[k].sliding) continue;
        const int32_t j = nl.pairs[k].partner;
        const auto u =
            relativeVelocity(s.p.vx[j] - s.p.vx[i], s.p.vy[j] - s.p.vy[i], nl.pairs[k].nx,
                             nl.pairs[k].ny, s.p.R[i] * s.p.w[i] + s.p.R[j] * s.p.w[j]);
        const double power = -u.tangential * (-kt * nl.xi[k]);
        ++sliding;
        if (power < 0)
          ++negative, negativePower -= power;
        else
          positivePower += power;
      }
    EXPECT_GT(sim.lastStepContactPower().sliding, 0.0) << "step " << step;
  }
  ASSERT_GT(sliding, 1000u);
  EXPECT_LT(static_cast<double>(negative) / sliding, 0.02) << negative << " of " << sliding;
  EXPECT_LT(negativePower, 1e-3 * positivePower);
}

TEST(EnergyIdentity, BulkDisksSpinWithHalfTheShearRate) {
  Scene sc = testing::quickScene(300, 0.5, 0.05, 3.0);
  Simulation sim(sc);
  sim.finishPreparation();
  while (!sim.done()) sim.advance(1000);
  double sum = 0;
  size_t n = 0;
  for (const auto& s : sim.samples())
    if (s.strain > 1.0) sum += s.omega_mean, ++n;
  ASSERT_GT(n, 10u);
  EXPECT_NEAR(sum / n / sc.gammaDot(), -0.5, 0.05) << "<omega> should be -gamma_dot/2";
}

// Energy bookkeeping over a window of steps, from a state restored from the same save.
struct Window {
  double P = 0, visc = 0, slid = 0, roll = 0, elasticChange = 0;
  double residual() const { return std::abs(P - visc - slid - roll) / P; }
  // The part explicit Euler adds beyond the elastic energy change.
  double systematic() const { return std::abs(P - visc - slid - roll - elasticChange) / P; }
};

Window measure(const Scene& scene, const std::vector<char>& saved, double strain) {
  BinaryReader in(saved.data(), saved.size());
  auto sim = Simulation::restore(scene, in, 1);
  const double dt = scene.dt();
  const int64_t steps = std::llround(strain / (scene.gammaDot() * dt));
  Window w;
  const double e0 = testing::normalElasticEnergy(sim->neighbors(), scene.kn());
  for (int64_t k = 0; k < steps; ++k) {
    sim->step();
    w.P += sim->lastStep().P_ext * dt;
    w.visc += sim->lastStep().D_visc * dt;
    const ContactPower c = sim->lastStepContactPower();
    w.slid += c.sliding * dt;
    w.roll += c.rolling * dt;
  }
  w.elasticChange = testing::normalElasticEnergy(sim->neighbors(), scene.kn()) - e0;
  return w;
}

// The scene's state 3 strains in: past the start-up and its pre-shear (2 strains), where the
// model's own wall holds p.
std::vector<char> savedPastPreshear(const Scene& sc) {
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(std::llround(3.0 / (sc.gammaDot() * sc.dt())));
  EXPECT_FALSE(sim.inPreshear());
  BinaryWriter saved;
  sim.save(saved);
  return saved.bytes();
}

TEST(EnergyBalance, TimeAveragedBalanceClosesWithinTwoPercent) {
  const Scene sc = testing::quickScene(250, 0.5, 0.02, 10.0);
  const Window w = measure(sc, savedPastPreshear(sc), 3.0);
  EXPECT_LT(w.residual(), 0.02);
  EXPECT_GT(w.slid, 0.0);
  EXPECT_GT(w.visc, 0.0);
}

TEST(EnergyBalance, SystematicResidualShrinksWithTheTimeStep) {
  const Scene sc = testing::quickScene(250, 0.5, 0.02, 10.0);
  const std::vector<char> saved = savedPastPreshear(sc);
  Scene coarse = sc, fine = sc;
  coarse.dt_factor = 0.2;
  fine.dt_factor = 0.05;
  const Window a = measure(coarse, saved, 0.3), b = measure(fine, saved, 0.3);
  ASSERT_GT(a.systematic(), 0.0);
  // First order: a quarter of dt should give clearly less than half the error.
  EXPECT_LT(b.systematic(), 0.5 * a.systematic())
      << "coarse " << a.systematic() << " fine " << b.systematic();
}

}  // namespace
}  // namespace shearlab
