// Lees-Edwards bulk shear (engine/physics/lees_edwards*.h): the sheared images in the neighbour
// list, a disk crossing the seam, affine flow without stress, the barostat, the energy
// identity, and bit-identical restarts and thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <set>

#include "engine/analysis/steady_state.h"
#include "engine/physics/lees_edwards.h"
#include "engine/physics/lees_edwards_images.h"
#include "engine/physics/rng.h"
#include "pair_sets.h"
#include "test_support.h"

namespace shearlab {
namespace {

State periodicBox(double Lx, double H, double offset) {
  State s;
  s.Lx = Lx;
  s.walls.yBottom = 0;
  s.walls.yTop = H;
  s.walls.topShift = offset;
  return s;
}

State randomBox(size_t n, double Lx, double H, double offset, uint64_t seed) {
  State s = periodicBox(Lx, H, offset);
  Rng rng(seed);
  s.p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.p.x[i] = rng.uniform(-0.2 * Lx, 1.2 * Lx);  // some outside the box: rebuild wraps them
    s.p.y[i] = rng.uniform(-0.3, H + 0.3);
    s.p.R[i] = rng.uniform(0.4, 0.6);
    s.p.id[i] = static_cast<int32_t>(i);
  }
  return s;
}

// The pair vector the contact kernel uses, through the listed images.
std::pair<double, double> listedVector(const State& s, int32_t i, const PairState& pk) {
  const int32_t j = pk.partner;
  return {s.p.x[j] - s.p.x[i] + pk.image * s.Lx + pk.imageY * s.walls.topShift,
          s.p.y[j] - s.p.y[i] + pk.imageY * s.walls.gap()};
}

TEST(LeesEdwards, CellListEqualsBruteForceWithAShiftAndAtItsWrap) {
  struct Case {
    size_t n;
    double Lx, H, offset;
  };
  const double L = 20;
  const Case cases[] = {{500, L, 20, 0.0},          {500, L, 20, 3.3},
                        {500, L, 20, L - 1e-3},      // at the wrap
                        {500, L, 20, 0.5 * L},       // half a box: the x image flips
                        {500, L, 20, 7.25 * L + 1},  // unwrapped: the rebuild wraps it
                        {500, L, 20, -2.6},         {300, 7, 40, 6.99},  // few cell columns
                        {60, 9, 5.5, 4.1},  // fewer than three rows: one row, all images
                        {800, 30, 12.5, 29.9}};
  uint64_t seed = 1;
  for (const auto& c : cases) {
    State s = randomBox(c.n, c.Lx, c.H, c.offset, seed++);
    NeighborList nl;
    nl.periodicY = true;
    nl.rebuild(s, 0.3, true);
    ASSERT_GE(s.walls.topShift, -0.5 * c.Lx);
    ASSERT_LT(s.walls.topShift, 0.5 * c.Lx);
    for (size_t i = 0; i < s.p.size(); ++i) {
      ASSERT_GE(s.p.y[i], 0.0);
      ASSERT_LT(s.p.y[i], c.H);
    }
    const auto got = listedIdPairs(s, nl);
    EXPECT_EQ(got.size(), nl.pairCount()) << "a pair is listed twice";
    EXPECT_EQ(got, bruteIdPairs(s, 0.3, true))
        << "Lx=" << c.Lx << " H=" << c.H << " off=" << c.offset;
    // The kernel's vector is the nearest image.
    for (size_t i = 0; i + 1 < nl.start.size(); ++i)
      for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        const auto [dx, dy] = listedVector(s, static_cast<int32_t>(i), nl.pairs[k]);
        const int32_t j = nl.pairs[k].partner;
        const ShearedImage m = nearestShearedImage(s.p.x[j] - s.p.x[i], s.p.y[j] - s.p.y[i], c.Lx,
                                                   c.H, s.walls.topShift);
        ASSERT_NEAR(dx, m.dx, 1e-9);
        ASSERT_NEAR(dy, m.dy, 1e-9);
      }
  }
}

TEST(LeesEdwards, ListStaysCompleteWhileTheOffsetMoves) {
  // Affine shear of every disk and of the offset, as the integrator does between rebuilds:
  // every contact the brute force finds (skin 0) is in the list until stale() says rebuild.
  const double Lx = 20, H = 20, gd = 0.1, dt = 0.01;
  State s = randomBox(500, Lx, H, Lx - 0.3, 5);  // the offset wraps during the test
  NeighborList nl;
  nl.periodicY = true;
  nl.rebuild(s, 0.3, false);
  int rebuilds = 0;
  for (int step = 0; step < 2000; ++step) {
    double maxDisp2 = 0;
    for (size_t i = 0; i < s.p.size(); ++i) {
      s.p.x[i] += gd * s.p.y[i] * dt;
      const double dx = s.p.x[i] - nl.x0[i] - gd * (s.time + dt - nl.time0) * nl.y0[i];
      maxDisp2 = std::max(maxDisp2, dx * dx);
    }
    s.walls.topShift += gd * H * dt;
    s.walls.topVx = gd * H;
    s.time += dt;
    if (nl.stale(maxDisp2, gd, s.time)) {
      nl.rebuild(s, 0.3, false);
      ++rebuilds;
    }
    if (step % 10 != 9) continue;  // brute force is O(n^2): every tenth step
    const auto listed = listedIdPairs(s, nl);
    for (const auto& pr : bruteIdPairs(s, 0.0, true))
      ASSERT_TRUE(listed.count(pr)) << "step " << step;
  }
  EXPECT_GT(rebuilds, 3);
}

TEST(LeesEdwards, DiskCrossingTheTopReappearsShiftedWithItsContactAndHistory) {
  const double Lx = 10, H = 10, offset = 3.7, U = 0.25;
  // A below the seam, B just under it and touching A; B then moves up through y = H.
  State s = testing::placeDisks({{4.0, 9.2, 0.5}, {4.3, 9.95, 0.5}}, Lx);
  s.walls.yTop = H;
  s.walls.topShift = offset;
  s.walls.topVx = U;
  NeighborList nl;
  nl.periodicY = true;
  nl.rebuild(s, 0.3, true);
  const ContactLaw law{1000, 500, 0.5};
  s.p.vx[testing::indexOf(s, 1)] = 0.2;  // B slides over A: the tangential spring loads
  testing::forcePass(s, nl, law, 0.01, false);
  testing::forcePass(s, nl, law, 0.01, true);
  ASSERT_EQ(nl.pairCount(), 1u);
  const double fn = nl.pairs[0].fn, xi = nl.xi[0];
  ASSERT_GT(fn, 0);
  ASSERT_NE(xi, 0);
  const int32_t owner0 = s.p.id[0];
  const double nx = nl.pairs[0].nx * (owner0 == 0 ? 1 : -1);  // from A to B
  const double ny = nl.pairs[0].ny * (owner0 == 0 ? 1 : -1);

  // B crosses the top, unwrapped; the rebuild brings it back at the bottom.
  const size_t b = testing::indexOf(s, 1);
  s.p.y[b] += 0.1, s.p.y[testing::indexOf(s, 0)] += 0.1;
  const double bxBefore = s.p.x[b], bvxBefore = s.p.vx[b];
  nl.rebuild(s, 0.3, true);
  const size_t a = testing::indexOf(s, 0), b2 = testing::indexOf(s, 1);
  EXPECT_NEAR(s.p.y[b2], 9.95 + 0.1 - H, 1e-12);
  EXPECT_NEAR(s.p.x[b2], bxBefore - offset, 1e-12);  // shifted back by the strain
  EXPECT_NEAR(s.p.vx[b2], bvxBefore - U, 1e-12);     // the image's velocity taken off
  ASSERT_EQ(nl.pairCount(), 1u);
  const PairState& pk = nl.pairs[0];
  EXPECT_NE(pk.imageY, 0);  // now a seam pair
  EXPECT_EQ(pk.fn, fn);
  EXPECT_EQ(nl.xi[0], xi);
  const double sign = static_cast<size_t>(nl.start[a + 1] - nl.start[a]) == 1 ? 1.0 : -1.0;
  EXPECT_NEAR(sign * pk.nx, nx, 1e-12);
  EXPECT_NEAR(sign * pk.ny, ny, 1e-12);
  // The same geometry through the image: the next force pass gives the same normal force.
  const size_t owner = sign > 0 ? a : b2;
  const auto [dx, dy] = listedVector(s, static_cast<int32_t>(owner), pk);
  EXPECT_NEAR(sign * dx, 0.3, 1e-12);
  EXPECT_NEAR(sign * dy, 0.75, 1e-12);
  testing::forcePass(s, nl, law, 0.01, false);
  EXPECT_NEAR(nl.pairs[0].fn, fn, 1e-9);
}

Scene bulkScene(int64_t N = 200, double mu = 0.5, double J = 0.05, double strain = 2.0) {
  Scene s = testing::quickScene(N, mu, J, strain);
  s.boundary = BoundaryKind::LeesEdwards;
  s.preshear_strain = 0.5;
  return s;
}

TEST(LeesEdwards, AffineFlowWithoutContactsGivesZeroStress) {
  // A dilute lattice carried by the affine flow across the seam many times: no force, no
  // stress, no power, and every disk moves at V^a = gamma_dot y.
  const double Lx = 20, H = 20, gd = 0.5, dt = 0.01;
  std::vector<testing::Disk> disks;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) disks.push_back({4.0 * c + 0.3 * r, 4.0 * r + 1.0, 0.5});
  State s = testing::placeDisks(disks, Lx);
  s.walls.yTop = H;
  s.walls.drag = 1e300;  // the box height stays put
  NeighborList nl;
  nl.periodicY = true;
  ContactLaw law{1000, 500, 0.5};
  LeesEdwards box(kPressure, &nl, &law);
  OverdampedExplicit integrator;
  nl.rebuild(s, 0.3, true);
  box.reindex(s);
  StepInputs in;
  in.dt = dt, in.gammaDot = gd, in.law = law, in.affineDilation = true, in.pressure = kPressure;
  double maxDisp2 = 0;
  for (int step = 0; step < 2000; ++step) {  // strain 10
    if (nl.stale(maxDisp2, gd, s.time)) nl.rebuild(s, 0.3, true), box.reindex(s);
    const StepRecord r = integrator.step(s, nl, &box, in);
    maxDisp2 = r.maxDisp2;
    in.previousValid = true;
    ASSERT_EQ(r.walls.topX, 0.0);
    ASSERT_EQ(r.walls.topY, 0.0);
    ASSERT_EQ(r.P_ext, 0.0);
    ASSERT_EQ(r.D_visc, 0.0);
    for (size_t i = 0; i < s.p.size(); ++i) {
      ASSERT_NEAR(s.p.vx[i], gd * (s.p.y[i] - s.p.vy[i] * dt), 1e-12);
      ASSERT_NEAR(s.p.w[i], -0.5 * gd, 1e-15);
    }
  }
  EXPECT_GT(nl.builds, 5);
  IntervalSums iv;
  SampleInputs sin{&s, &nl, law.kn, true, gd, dt, 0.0};
  sin.periodicY = true;
  const Sample sample = measureSample(sin, iv, ContactPower{});
  EXPECT_EQ(sample.contacts, 0.0);
  EXPECT_EQ(sample.bulk_disks, 25.0);
  EXPECT_NEAR(sample.phi, 25 * M_PI * 0.25 / (Lx * H), 1e-12);
  EXPECT_NEAR(sample.L, 0.0, 1e-9);
}

TEST(LeesEdwards, EnergyIdentityClosesAtEveryStep) {
  // P_ext = -(U, dH/dt) . F_seam (the image row's work) = D_visc + D_cont per step.
  for (double mu : {0.0, 0.5}) {
    Simulation sim(bulkScene(150, mu, 0.05));
    sim.finishPreparation();
    sim.advance(200);
    for (int k = 0; k < 300; ++k) {
      sim.advance(1);
      const ContactPower c = sim.lastStepContactPower();
      const StepRecord& r = sim.lastStep();
      const double scale = std::abs(r.P_ext) + std::abs(r.D_visc) + std::abs(c.total());
      ASSERT_GT(std::abs(r.P_ext), 0.0);
      ASSERT_NEAR((r.P_ext - r.D_visc - c.total()) / scale, 0.0, 1e-11)
          << "mu_p " << mu << " step " << k;
    }
  }
}

TEST(LeesEdwards, BarostatHoldsThePressureWhateverItsRate) {
  // The steady mean of p is the imposed 1 within error bars, and the steady phi does not depend
  // on the barostat's time constant.
  std::vector<double> phi, phiError;
  for (double rate : {0.1, 1.0}) {
    Scene scene = bulkScene(200, 0.5, 0.05, 12.0);
    scene.barostat_rate = rate;
    scene.preshear_strain = 1.0;
    Simulation sim(scene);
    while (!sim.done()) sim.advance(10000);
    const SteadyState st = estimateWindow(sim.samples(), 3.0, 1.0);
    const Estimate p = st.values.at("p"), f = st.values.at("phi"), mu = st.values.at("mu");
    EXPECT_NEAR(p.mean, 1.0, 3 * p.error + 1e-3) << "rate " << rate;
    EXPECT_LT(p.error, 0.1);
    EXPECT_GT(mu.mean, 0.1);
    std::printf("barostat_rate %g: p %.4f +- %.4f, phi %.4f +- %.4f, mu %.4f +- %.4f\n", rate,
                p.mean, p.error, f.mean, f.error, mu.mean, mu.error);
    phi.push_back(f.mean), phiError.push_back(f.error);
    RecordProperty("phi_rate_" + std::to_string(rate), std::to_string(f.mean));
  }
  EXPECT_NEAR(phi[0], phi[1], 3 * std::hypot(phiError[0], phiError[1]));
}

std::vector<char> stateBytes(const Simulation& sim) {
  BinaryWriter w;
  sim.save(w);
  return w.bytes();
}

TEST(LeesEdwards, ThreadCountAndCheckpointResumeAreBitIdentical) {
  const Scene scene = bulkScene(300, 0.5, 0.05, 0.4);
  Simulation one(scene, 1), two(scene, 2);
  one.finishPreparation();
  one.advance(2000);
  const std::vector<char> saved = stateBytes(one);
  BinaryReader in(saved.data(), saved.size());
  auto resumed = Simulation::restore(scene, in, 2);
  while (!one.done()) one.advance(1000);
  while (!two.done()) two.advance(1000);
  while (!resumed->done()) resumed->advance(1000);
  ASSERT_GT(one.neighbors().rows(), 3u);
  EXPECT_EQ(stateBytes(one), stateBytes(two)) << "one vs two threads";
  EXPECT_EQ(stateBytes(one), stateBytes(*resumed)) << "resumed from a checkpoint";
}

TEST(LeesEdwards, SnapshotHasTheDisksInsideTheBox) {
  Simulation sim(bulkScene(150, 0.5, 0.05, 1.0));
  sim.finishPreparation();
  sim.advance(3000);
  const auto snap = sim.snapshot();
  EXPECT_TRUE(snap->leesEdwards);
  for (size_t i = 0; i < snap->size(); ++i) {
    EXPECT_GE(snap->y[i], snap->yBottom);
    EXPECT_LT(snap->y[i], snap->yTop);
    EXPECT_GE(snap->x[i], 0);
    EXPECT_LT(snap->x[i], snap->Lx);
  }
}

}  // namespace
}  // namespace shearlab
