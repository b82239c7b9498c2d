// Single-pair force law: normal spring, tangential spring, Coulomb cap and sliding flag,
// history that turns with the contact, torques, Newton's third law, frictionless mode.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/physics/drag.h"
#include "engine/physics/rng.h"
#include "test_support.h"

namespace shearlab {
namespace {
using testing::Disk;
using testing::forcePass;
using testing::indexOf;
using testing::placeDisks;

constexpr double kKn = 1000, kKt = 500;

TEST(ContactLaw, NormalForceIsHarmonicRepulsionAlongTheNormal) {
  // Disk 1 up and to the right of disk 0, overlapping by h = 0.01.
  const double R0 = 0.5, R1 = 0.4, h = 0.01, angle = 0.3;
  const double d = R0 + R1 - h;
  State s = placeDisks({{10, 10, R0}, {10 + d * std::cos(angle), 10 + d * std::sin(angle), R1}});
  NeighborList nl;
  nl.rebuild(s, 0.3, false);
  forcePass(s, nl, ContactLaw{kKn, kKt, 0}, 1e-3);
  const size_t a = indexOf(s, 0), b = indexOf(s, 1);
  const double f = kKn * h;
  EXPECT_NEAR(s.p.fx[b], f * std::cos(angle), 1e-12);
  EXPECT_NEAR(s.p.fy[b], f * std::sin(angle), 1e-12);
  EXPECT_NEAR(s.p.fx[a], -f * std::cos(angle), 1e-12);
  EXPECT_NEAR(s.p.fy[a], -f * std::sin(angle), 1e-12);
}

TEST(ContactLaw, NoForceWithoutOverlap) {
  State s = placeDisks({{10, 10, 0.5}, {11.001, 10, 0.5}});
  NeighborList nl;
  nl.rebuild(s, 0.3, true);
  ASSERT_EQ(nl.pairCount(), 1u);  // within the skin, so listed
  forcePass(s, nl, ContactLaw{kKn, kKt, 0.5}, 1e-3);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(s.p.fx[i], 0.0);
    EXPECT_EQ(s.p.fy[i], 0.0);
  }
  EXPECT_EQ(nl.pairs[0].fn, 0.0);
}

// Two overlapping disks, the upper one moving along x relative to the lower one.
struct SlidingPair {
  State s;
  NeighborList nl;
  size_t lower, upper;
  SlidingPair(double vx, double mu, double dt, double omegaUpper = 0) {
    s = placeDisks({{10, 10, 0.5}, {10, 10.99, 0.5}});  // n = (0, 1), t = (-1, 0), h = 0.01
    nl.rebuild(s, 0.3, true);
    lower = indexOf(s, 0), upper = indexOf(s, 1);
    const ContactLaw law{kKn, kKt, mu};
    forcePass(s, nl, law, dt);  // creates the contact with xi = 0
    s.p.vx[upper] = vx;
    s.p.w[upper] = omegaUpper;
    forcePass(s, nl, law, dt);  // xi += u_T dt, then forces
  }
};

TEST(ContactLaw, TangentialSpringOpposesSlidingBelowTheCap) {
  const double vx = 1.0, dt = 1e-4;
  SlidingPair p(vx, 0.5, dt);
  // u_T = (V_j - V_i) . t = -vx, so xi = -vx dt and f_T = k_t vx dt along t = -x.
  const double fT = kKt * vx * dt;
  EXPECT_NEAR(p.nl.xi[0], -vx * dt, 1e-15);
  EXPECT_NEAR(p.s.p.fx[p.upper], -fT, 1e-12);  // resists the motion along +x
  EXPECT_NEAR(p.s.p.fx[p.lower], fT, 1e-12);
  EXPECT_EQ(p.nl.pairs[0].sliding, 0) << "below the cap the contact rolls";
  // Torques -R f_T on both disks.
  EXPECT_NEAR(p.s.p.tq[p.upper], -0.5 * fT, 1e-12);
  EXPECT_NEAR(p.s.p.tq[p.lower], -0.5 * fT, 1e-12);
}

TEST(ContactLaw, CoulombCapLimitsTheTangentialForceAndFlagsSliding) {
  const double mu = 0.3, dt = 1e-3, vx = 50.0;  // k_t vx dt = 25 >> mu f_N = 3
  SlidingPair p(vx, mu, dt);
  const double fN = kKn * 0.01;
  EXPECT_NEAR(std::abs(p.s.p.fx[p.upper]), mu * fN, 1e-12);
  EXPECT_LT(p.s.p.fx[p.upper], 0.0);
  EXPECT_EQ(p.nl.pairs[0].sliding, 1);
  EXPECT_NEAR(std::abs(p.nl.xi[0]), mu * fN / kKt, 1e-15) << "spring reset to the cap";
}

TEST(ContactLaw, RollingWithoutSlipLoadsNoSpring) {
  // The upper disk rolls on the lower one: contact point velocity V_j + w_j R_j (for n = +y)
  // vanishes when w = -vx / R: u_T = 0 and no tangential force.
  const double vx = 1.0;
  SlidingPair p(vx, 0.5, 1e-3, -vx / 0.5);
  EXPECT_NEAR(p.nl.xi[0], 0.0, 1e-15);
  EXPECT_NEAR(p.s.p.fx[p.upper], 0.0, 1e-12);
}

TEST(ContactLaw, DiskPushedAlongPlusXOverAFixedOneSpinsClockwise) {
  SlidingPair p(1.0, 0.5, 1e-3);
  const double omega = p.s.p.tq[p.upper] / rotationalDrag(0.5);  // omega^a = 0 here
  EXPECT_LT(omega, 0.0) << "clockwise is negative";
}

TEST(ContactLaw, TangentialHistoryTurnsWithTheContact) {
  // Load a spring, then turn the pair rigidly about its midpoint by 90 degrees with no
  // relative motion: xi is stored along t, so the tangential force turns with the pair.
  SlidingPair p(1.0, 0.5, 1e-4);
  const double fxBefore = p.s.p.fx[p.upper], fyBefore = p.s.p.fy[p.upper];
  State& s = p.s;
  for (size_t i : {p.lower, p.upper}) {
    const double x = s.p.x[i] - 10, y = s.p.y[i] - 10.495;
    s.p.x[i] = 10 - y;
    s.p.y[i] = 10.495 + x;
    s.p.vx[i] = s.p.vy[i] = s.p.w[i] = 0;
  }
  forcePass(s, p.nl, ContactLaw{kKn, kKt, 0.5}, 1e-4);
  // A rotation by +90 degrees maps (fx, fy) to (-fy, fx).
  EXPECT_NEAR(s.p.fx[p.upper], -fyBefore, 1e-9);
  EXPECT_NEAR(s.p.fy[p.upper], fxBefore, 1e-9);
}

TEST(ContactLaw, HistoryIsErasedWhenDisksSeparate) {
  SlidingPair p(1.0, 0.5, 1e-4);
  ASSERT_NE(p.nl.xi[0], 0.0);
  p.s.p.y[p.upper] += 0.02;  // apart, but still within the skin
  forcePass(p.s, p.nl, ContactLaw{kKn, kKt, 0.5}, 1e-4);
  EXPECT_EQ(p.nl.xi[0], 0.0);
  p.s.p.y[p.upper] -= 0.02;  // touching again: a new contact starts from zero
  p.s.p.vx[p.upper] = 0;
  forcePass(p.s, p.nl, ContactLaw{kKn, kKt, 0.5}, 1e-4);
  EXPECT_EQ(p.nl.xi[0], 0.0);
  EXPECT_NEAR(p.s.p.fx[p.upper], 0.0, 1e-12);
}

TEST(ContactLaw, FrictionlessKeepsNoTangentialStateAndNoTorques) {
  State s = placeDisks({{10, 10, 0.5}, {10.3, 10.9, 0.5}});
  NeighborList nl;
  nl.rebuild(s, 0.3, false);
  EXPECT_TRUE(nl.xi.empty());
  s.p.vx[0] = 3.0;
  forcePass(s, nl, ContactLaw{kKn, kKt, 0}, 1e-3);
  forcePass(s, nl, ContactLaw{kKn, kKt, 0}, 1e-3);
  EXPECT_EQ(s.p.tq[0], 0.0);
  EXPECT_EQ(s.p.tq[1], 0.0);
}

TEST(ContactLaw, NewtonsThirdLawForForcesAndAngularMomentum) {
  // Random dense frictional configuration with random velocities, away from the periodic
  // seam: the assembled forces sum to zero, and the assembled angular momentum balance
  // sum (r x F + tau) equals -sum h f_T, because the model's torques use the radii as lever
  // arms rather than the distances to the contact point.
  Rng rng(4);
  std::vector<testing::Disk> disks;
  for (int i = 0; i < 300; ++i)
    disks.push_back({rng.uniform(20, 35), rng.uniform(0, 15), rng.uniform(0.4, 0.6)});
  State s = placeDisks(disks, 100.0);
  NeighborList nl;
  nl.rebuild(s, 0.3, true);
  const ContactLaw law{kKn, kKt, 0.4};
  forcePass(s, nl, law, 1e-3);
  for (size_t i = 0; i < s.p.size(); ++i)
    s.p.vx[i] = rng.uniform(-1, 1), s.p.vy[i] = rng.uniform(-1, 1), s.p.w[i] = rng.uniform(-2, 2);
  forcePass(s, nl, law, 1e-3);
  double Fx = 0, Fy = 0, L = 0, scale = 0, Lscale = 0;
  for (size_t i = 0; i < s.p.size(); ++i) {
    Fx += s.p.fx[i], Fy += s.p.fy[i];
    scale += std::abs(s.p.fx[i]) + std::abs(s.p.fy[i]);
    const double torque = s.p.x[i] * s.p.fy[i] - s.p.y[i] * s.p.fx[i];
    L += torque + s.p.tq[i];
    Lscale += std::abs(torque);
  }
  double expected = 0;
  size_t sliding = 0;
  for (size_t k = 0; k < nl.pairCount(); ++k) {
    expected -= (nl.pairs[k].fn / kKn) * (-kKt * nl.xi[k]);
    sliding += nl.pairs[k].sliding;
  }
  ASSERT_GT(scale, 1.0);
  ASSERT_GT(sliding, 0u) << "the check should include sliding contacts";
  EXPECT_NEAR(Fx / scale, 0.0, 1e-14);
  EXPECT_NEAR(Fy / scale, 0.0, 1e-14);
  EXPECT_NEAR((L - expected) / Lscale, 0.0, 1e-12);
  EXPECT_GT(std::abs(expected) / Lscale, 1e-6) << "the overlap correction should be visible";
}

TEST(Drag, IsolatedDiskInTheAffineFlowFeelsNoForce) {
  // A lone free disk between walls far away moves with the affine flow and spins with the
  // fluid: zero drag force and torque, so its velocity is exactly V^a and omega^a.
  Scene sc = testing::quickScene(150, 0.5, 0.1);
  sc.preshear_strain = 0;  // the model's drag, not the pre-shear barostat's dilating flow
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(50);
  // Find bulk disks without contacts: their velocity equals the affine flow.
  const State& s = sim.state();
  const NeighborList& nl = sim.neighbors();
  std::vector<int> contacts(s.p.size(), 0);
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
      if (nl.pairs[k].fn > 0) ++contacts[i], ++contacts[nl.pairs[k].partner];
  int checked = 0;
  for (size_t i = 0; i < s.p.size(); ++i) {
    if (!s.p.isFree(i) || contacts[i]) continue;
    const double y = s.p.y[i] - s.p.vy[i] * sim.dt();
    EXPECT_NEAR(s.p.vx[i], sc.gammaDot() * (y - s.walls.yBottom), 1e-12);
    EXPECT_EQ(s.p.vy[i], 0.0);
    EXPECT_NEAR(s.p.w[i], -0.5 * sc.gammaDot(), 1e-15);
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no rattler found to check";
}

}  // namespace
}  // namespace shearlab
