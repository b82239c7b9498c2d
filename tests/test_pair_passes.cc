// The force pass's two ways through the pairs (contacts.h PairPass): the per-disk kernel and
// the listed one, which lists the touching pairs branch-free first, give the same bits (forces,
// torques, contact states, powers, virial) on walls and in a Lees-Edwards box, with and
// without friction, with and without the previous step's velocities, on one thread and two,
// while contacts form and open; so the automatic choice, made per thread, leaves the pass
// thread-count invariant to the bit; both sum a Lees-Edwards box's contact virial.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "test_support.h"

namespace shearlab {
namespace {

// A sheared packing whose disks then moved by a few Delta at random, whose box narrowed by
// 0.03 D (pairs across the x seam close in) and, in a Lees-Edwards box, whose images moved by
// 0.1 D along the sheared seam (all within the skin), so that in the pass some stored contacts
// open and some pairs touch for the first time, across both periodic seams too.
struct Jittered {
  State state;
  NeighborList neighbors;
  ContactLaw law;
  double dt;
};
Jittered jitteredState(double mu, BoundaryKind boundary) {
  Scene sc = testing::quickScene(400, mu, 0.01, 0.3);
  sc.boundary = boundary;
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(300);
  Jittered j{sim.state(), sim.neighbors(), sim.contactLaw(), sim.dt()};
  // A k_t whose reciprocal is far from exact: a stretch computed as a product in one kernel
  // and a quotient in the other then differs in half the sliding contacts (1 in 8 at 500).
  j.law.kt = 0.499 * j.law.kn;
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 5e-3);
  for (size_t i = 0; i < j.state.p.size(); ++i)
    if (j.state.p.isFree(i)) j.state.p.x[i] += gauss(rng), j.state.p.y[i] += gauss(rng);
  j.state.Lx -= 0.03;
  if (boundary == BoundaryKind::LeesEdwards) j.state.walls.topShift += 0.1;
  return j;
}

ContactPower forcePass(Jittered& j, PairPass pass, int threads = 1, bool previousValid = true) {
  ContactPower power;
  computeContactForces(j.state, j.neighbors, j.law, j.dt, previousValid, power, threads, nullptr,
                       pass);
  return power;
}

// Bit for bit (EXPECT_EQ on doubles would let -0 pass for +0 and fail on NaN).
template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  // (memcmp of an empty vector's null data would be undefined)
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every number the pass writes, bit for bit.
void expectSameBits(const Jittered& a, const Jittered& b, const ContactPower& pa,
                    const ContactPower& pb) {
  EXPECT_TRUE(sameBits(a.state.p.fx, b.state.p.fx));
  EXPECT_TRUE(sameBits(a.state.p.fy, b.state.p.fy));
  EXPECT_TRUE(sameBits(a.state.p.tq, b.state.p.tq));
  EXPECT_TRUE(sameBits(a.neighbors.xi, b.neighbors.xi));
  EXPECT_TRUE(sameBits(pa.normal, pb.normal));
  EXPECT_TRUE(sameBits(pa.sliding, pb.sliding));
  EXPECT_TRUE(sameBits(pa.rolling, pb.rolling));
  ASSERT_EQ(a.neighbors.pairs.size(), b.neighbors.pairs.size());
  for (size_t k = 0; k < a.neighbors.pairs.size(); ++k) {
    const PairState &x = a.neighbors.pairs[k], &y = b.neighbors.pairs[k];
    ASSERT_TRUE(sameBits(x.fn, y.fn) && sameBits(x.nx, y.nx) && sameBits(x.ny, y.ny) &&
                x.sliding == y.sliding)
        << "pair " << k;
  }
  EXPECT_TRUE(sameBits(a.neighbors.virialX, b.neighbors.virialX));
  EXPECT_TRUE(sameBits(a.neighbors.virialY, b.neighbors.virialY));
}

TEST(PairPasses, ListedKernelGivesThePerDiskBits) {
  for (BoundaryKind boundary : {BoundaryKind::Walls, BoundaryKind::LeesEdwards})
    for (double mu : {0.5, 0.0}) {
      SCOPED_TRACE(::testing::Message() << "mu_p " << mu << " boundary " << int(boundary));
      const Jittered start = jitteredState(mu, boundary);
      Jittered a = start, b = start;
      const ContactPower pa = forcePass(a, PairPass::PerDisk);
      const ContactPower pb = forcePass(b, PairPass::Listed);
      expectSameBits(a, b, pa, pb);
      Jittered two = start;  // each thread's rows listed
      expectSameBits(a, two, pa, forcePass(two, PairPass::Listed, 2));
      Jittered coldA = start, coldB = start;  // no previous step's velocities: no lagged power
      const ContactPower ca = forcePass(coldA, PairPass::PerDisk, 1, false);
      expectSameBits(coldA, coldB, ca, forcePass(coldB, PairPass::Listed, 1, false));
      int opened = 0, formed = 0, formedAcrossX = 0, formedAcrossY = 0, sliding = 0;
      const auto& before = start.neighbors.pairs;
      const auto& after = a.neighbors.pairs;
      for (size_t k = 0; k < after.size(); ++k) {
        opened += before[k].fn > 0 && after[k].fn == 0;
        const bool newContact = before[k].fn == 0 && after[k].fn > 0;
        formed += newContact;
        formedAcrossX += newContact && after[k].image != 0;
        formedAcrossY += newContact && after[k].imageY != 0;
        sliding += after[k].sliding;
      }
      EXPECT_GT(opened, 0) << "some stored contacts must open in the pass";
      EXPECT_GT(formed, 0) << "some pairs must touch for the first time";
      EXPECT_GT(formedAcrossX, 0) << "across the x seam too";
      if (boundary == BoundaryKind::LeesEdwards) {
        EXPECT_GT(formedAcrossY, 0) << "and across the sheared one";
      }
      if (mu > 0) {
        EXPECT_GT(sliding, 0);
      }
    }
}

// sum over touching pairs of r_y F, with r = (R_i + R_j - h) n from the stored contact (the
// Lees-Edwards box's former pass of its own).
std::pair<double, double> storedVirial(const Jittered& j) {
  const NeighborList& nl = j.neighbors;
  const Particles& p = j.state.p;
  double vx = 0, vy = 0;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (pk.fn <= 0) continue;
      const double fT = nl.xi.empty() ? 0.0 : -j.law.kt * nl.xi[k];
      const double ry = (p.R[i] + p.R[pk.partner] - pk.fn / j.law.kn) * pk.ny;
      vx += ry * (pk.fn * pk.nx - fT * pk.ny);
      vy += ry * (pk.fn * pk.ny + fT * pk.nx);
    }
  return {vx, vy};
}

TEST(PairPasses, BothKernelsSumTheContactVirialInALeesEdwardsBox) {
  // The pass's virial against the pairs' stored contacts, through the seam's images too; with
  // walls, which do not read it, it is not summed.
  for (PairPass pass : {PairPass::PerDisk, PairPass::Listed}) {
    SCOPED_TRACE(::testing::Message() << "pass " << int(pass));
    Jittered j = jitteredState(0.5, BoundaryKind::LeesEdwards);
    forcePass(j, pass);
    const auto [vx, vy] = storedVirial(j);
    const double scale = std::abs(vx) + std::abs(vy);
    ASSERT_GT(std::abs(vy), 0.0);
    EXPECT_NEAR(j.neighbors.virialX, vx, 1e-12 * scale);
    EXPECT_NEAR(j.neighbors.virialY, vy, 1e-12 * scale);
    Jittered walls = jitteredState(0.5, BoundaryKind::Walls);
    forcePass(walls, pass);
    EXPECT_TRUE(std::isnan(walls.neighbors.virialY));
  }
}

TEST(PairPasses, AutomaticChoiceMadePerThreadKeepsTheBits) {
  // A triangular lattice of overlapping disks, ~3 touching pairs per disk: above
  // kListedPassPairs on one thread, below it in each half on two, so that one and two
  // threads run different kernels.
  std::vector<testing::Disk> disks;
  constexpr int kSide = 100;
  constexpr double kSpacing = 0.98;
  for (int r = 0; r < kSide; ++r)
    for (int c = 0; c < kSide; ++c)
      disks.push_back({(c + 0.5 * (r % 2)) * kSpacing, 2.0 + r * kSpacing * std::sqrt(0.75), 0.5});
  Jittered lattice{testing::placeDisks(disks, kSide * kSpacing), NeighborList{},
                   ContactLaw{1000, 500, 0.5}, 1e-3};
  lattice.neighbors.rebuild(lattice.state, 0.3, true);
  ASSERT_GE(lattice.neighbors.pairCount(), kListedPassPairs);
  ASSERT_LT(lattice.neighbors.pairCount(), 2 * kListedPassPairs * 9 / 10);
  Jittered one = lattice, two = lattice, perDisk = lattice;
  const ContactPower p1 = forcePass(one, PairPass::Automatic, 1);
  const ContactPower p2 = forcePass(two, PairPass::Automatic, 2);
  const ContactPower pd = forcePass(perDisk, PairPass::PerDisk, 1);
  expectSameBits(one, two, p1, p2);
  expectSameBits(one, perDisk, p1, pd);
  int touching = 0;
  for (const PairState& pk : one.neighbors.pairs) touching += pk.fn > 0;
  EXPECT_GT(touching, 2 * kSide * kSide) << "a dense packing, not a sparse one";
}

}  // namespace
}  // namespace shearlab
