// The force pass's two ways through the pairs (contacts.h PairPass): the per-disk kernel and
// the listed one, which lists the touching pairs branch-free first, give the same bits (forces,
// torques, contact states, powers, virial) on walls and in a Lees-Edwards box, with and
// without friction, with and without the previous step's velocities, on one thread and two,
// while contacts form and open; so the automatic choice, made per thread, leaves the pass
// thread-count invariant to the bit; both sum a Lees-Edwards box's contact virial. The listed
// kernel keeps its near pairs (near_pairs.h) from pass to pass, and lists them again before a
// pair it left out can touch: after a jump, a slide of the sheared seam or a narrower box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <utility>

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

// Moves both copies alike between passes, as a run's steps would: a random non-affine step of
// `jitter` D per free disk and an affine shear dS of all (x += dS y; the Lees-Edwards seam
// slides by dS H with it).
void moveAlike(Jittered& a, Jittered& b, std::mt19937& rng, double jitter, double dS) {
  std::normal_distribution<double> gauss(0.0, jitter);
  for (size_t i = 0; i < a.state.p.size(); ++i) {
    const bool free = a.state.p.isFree(i);
    const double dx = dS * a.state.p.y[i] + (free ? gauss(rng) : 0.0);
    const double dy = free ? gauss(rng) : 0.0;
    for (Jittered* j : {&a, &b}) j->state.p.x[i] += dx, j->state.p.y[i] += dy;
  }
  for (Jittered* j : {&a, &b}) {
    j->state.strain += dS;
    if (j->neighbors.periodicY) j->state.walls.topShift += dS * j->state.walls.gap();
  }
}

int64_t listings(const Jittered& j) {
  int64_t n = 0;
  for (const NearPairs& near : j.neighbors.near) n += near.listings;
  return n;
}

// Pairs that touch after a pass and did not before it.
int formedContacts(const std::vector<PairState>& before, const std::vector<PairState>& after) {
  int formed = 0;
  for (size_t k = 0; k < after.size(); ++k) formed += before[k].fn == 0 && after[k].fn > 0;
  return formed;
}

TEST(PairPasses, ListedKernelKeepsItsNearPairsAndTheBitsFromPassToPass) {
  constexpr int kPasses = 60;
  for (BoundaryKind boundary : {BoundaryKind::Walls, BoundaryKind::LeesEdwards})
    for (int threads : {1, 2}) {
      SCOPED_TRACE(::testing::Message() << "boundary " << int(boundary) << " threads " << threads);
      Jittered a = jitteredState(0.5, boundary), b = a;
      std::mt19937 rng(5);
      int formed = 0;
      for (int pass = 0; pass < kPasses; ++pass) {
        const std::vector<PairState> before = a.neighbors.pairs;
        const ContactPower pa = forcePass(a, PairPass::PerDisk, threads);
        const ContactPower pb = forcePass(b, PairPass::Listed, threads);
        expectSameBits(a, b, pa, pb);
        if (::testing::Test::HasFailure()) return;
        formed += formedContacts(before, a.neighbors.pairs);
        moveAlike(a, b, rng, 3e-4, 1e-3);
      }
      EXPECT_GT(formed, 100) << "contacts must keep forming";
      // Kept for several passes, and listed again as the disks moved.
      EXPECT_GE(listings(b), 3 * threads);
      EXPECT_LE(listings(b), kPasses * threads / 3);
    }
}

TEST(PairPasses, NearPairsMarginFollowsTheMotion) {
  // Lists outrun within a few passes widen their margin up to a quarter of the skin; lists
  // held for many passes narrow it.
  Jittered a = jitteredState(0.5, BoundaryKind::Walls), b = a;
  std::mt19937 rng(9);
  const double skin = a.neighbors.skin;
  const auto margin = [&] { return b.neighbors.near.at(0).margin(); };
  forcePass(b, PairPass::Listed);
  const double first = margin();
  EXPECT_LT(first, 0.25 * skin);
  for (int pass = 0; pass < 30; ++pass) {
    moveAlike(a, b, rng, 2e-3, 0.0);
    forcePass(b, PairPass::Listed);
  }
  EXPECT_EQ(margin(), 0.25 * skin) << "widened to its limit";
  for (int pass = 0; pass < 60; ++pass) {
    moveAlike(a, b, rng, 0.0, 1.4e-3);  // about 40 passes to outrun a quarter skin
    forcePass(b, PairPass::Listed);
  }
  EXPECT_LT(margin(), 0.25 * skin) << "narrowed";
  EXPECT_GE(margin(), first) << "not below what the motion asks";
}

std::vector<char> stateBytes(const Simulation& sim) {
  BinaryWriter w;
  sim.save(w);
  return w.bytes();
}

TEST(PairPasses, RunsForcedToEitherKernelStepAlikeToTheBit) {
  // Whole steps on two threads with the near pairs kept between them: the step that moves
  // each row inside the force pass, neighbour rebuilds, a checkpoint restored halfway, a
  // stretch on one thread; on walls, in a Lees-Edwards box (and one only a row high),
  // inertial, and in the adaptive step's substeps.
  struct Variant {
    const char* name;
    std::function<void(Scene&)> set;
    int stretch = 1;      // steps times this: a wider skin's near pairs are listed less often
    bool rebuilt = true;  // whether the neighbour lists are rebuilt within the run
    bool oneRow = false;  // the box one cell row high (then one thread holds every row)
  };
  const Variant variants[] = {
      {"walls", [](Scene&) {}},
      {"Lees-Edwards", [](Scene& s) { s.boundary = BoundaryKind::LeesEdwards; }},
      {"one-row Lees-Edwards",  // every pair through whichever image, all in one row
       [](Scene& s) {
         s.boundary = BoundaryKind::LeesEdwards;
         s.N = 150;
         s.aspect = 1.7;  // ~12 D high: below three rows of a 3 D skin's 4.2 D
         s.skin = 3.0;    // (not rebuilt within the run)
         s.strain = 20;
       },
       4, false, true},
      {"inertial",
       [](Scene& s) {
         s.integrator = IntegratorKind::Inertial;
         s.density = 20;
       }},
      {"adaptive", [](Scene& s) { s.adaptive_dt = true; }},
  };
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    Scene sc = testing::quickScene(400, 0.5, 0.05, 0.3);  // J: a rebuild every ~100 steps
    v.set(sc);
    Simulation perDisk(sc, 2), listed(sc, 2);
    perDisk.setPairPass(PairPass::PerDisk);
    listed.setPairPass(PairPass::Listed);
    const int64_t n = v.stretch;
    for (Simulation* sim : {&perDisk, &listed}) sim->finishPreparation(), sim->advance(150 * n);
    if (v.oneRow) {
      ASSERT_EQ(listed.neighbors().rows(), 1u)
          << "the box is meant to be one row high: H " << listed.state().walls.gap() << ", cut "
          << listed.neighbors().maxContactDistance + listed.neighbors().skin;
    }
    const std::vector<char> halfway = stateBytes(listed);
    ASSERT_EQ(stateBytes(perDisk), halfway);
    BinaryReader in(halfway.data(), halfway.size());
    const auto restored = Simulation::restore(sc, in, 2);
    restored->setPairPass(PairPass::Listed);
    const int64_t builds = perDisk.neighbors().builds;
    perDisk.advance(250 * n), restored->advance(100 * n);
    restored->setThreads(1);  // another split of the rows (not of one row), then back
    restored->advance(50 * n);
    restored->setThreads(2);
    restored->advance(100 * n);
    EXPECT_EQ(stateBytes(perDisk), stateBytes(*restored));
    if (v.rebuilt) {
      EXPECT_GT(perDisk.neighbors().builds, builds) << "the lists must be rebuilt on the way";
    }
    int64_t listings = 0, updates = 0;
    for (const NearPairs& near : restored->neighbors().near)
      listings += near.listings, updates += near.updates;
    EXPECT_GT(listings, 2);
    EXPECT_LT(listings, updates / 3) << "kept for several passes";
  }
}

// Copies whose near pairs have been listed and then held for a few passes.
std::pair<Jittered, Jittered> settledCopies(BoundaryKind boundary, int threads) {
  Jittered a = jitteredState(0.5, boundary), b = a;
  std::mt19937 rng(7);
  for (int pass = 0; pass < 5; ++pass) {
    forcePass(a, PairPass::PerDisk, threads), forcePass(b, PairPass::Listed, threads);
    moveAlike(a, b, rng, 1e-5, 0.0);
  }
  EXPECT_EQ(listings(b), threads) << "the test means held lists";
  return {a, b};
}

// One more pass on both after `change`, which must make some pair touch; on threads, one list
// or more listed again.
void expectCaught(std::pair<Jittered, Jittered> copies, int threads,
                  const std::function<void(Jittered&)>& change, bool forms = true) {
  auto& [a, b] = copies;
  const int64_t before = listings(b);
  change(a), change(b);
  const std::vector<PairState> pairs = a.neighbors.pairs;
  const ContactPower pa = forcePass(a, PairPass::PerDisk, threads);
  const ContactPower pb = forcePass(b, PairPass::Listed, threads);
  if (forms) {
    EXPECT_GT(formedContacts(pairs, a.neighbors.pairs), 0);
  }
  expectSameBits(a, b, pa, pb);
  EXPECT_GT(listings(b), before) << "listed again";
}

// A pair 0.02-0.1 D apart, and one of its free disks moved so that the pair overlaps by 1e-3
// (the jump tests take pairs their list left out).
// pick(i, k, dx, dy), for owner i, pair k and their separation, says which disk moves: 0 this
// pair is not the one, 1 the owner, 2 the partner.
struct Jump {
  int32_t disk = -1;
  double dx = 0, dy = 0;
};
Jump findJump(const Jittered& a, const std::function<int(int32_t, int32_t, double, double)>& pick) {
  const NeighborList& nl = a.neighbors;
  const Particles& p = a.state.p;
  const WallState& w = a.state.walls;
  for (int32_t i = 0; i + 1 < static_cast<int32_t>(nl.start.size()); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      const int32_t j = pk.partner;
      const double dx = p.x[j] - p.x[i] + pk.image * a.state.Lx + pk.imageY * w.topShift;
      const double dy = p.y[j] - p.y[i] + pk.imageY * w.gap();
      const double dist = std::hypot(dx, dy), gap = dist - p.R[i] - p.R[j];
      if (gap < 0.02 || gap > 0.1) continue;
      const int mover = pick(i, k, dx, dy);
      if (mover == 0 || !p.isFree(mover == 1 ? i : j)) continue;
      const double by = (mover == 1 ? 1 : -1) * (gap + 1e-3) / dist;
      return {mover == 1 ? i : j, by * dx, by * dy};
    }
  return {};
}

void expectJumpCaught(
    BoundaryKind boundary, int threads,
    const std::function<int(const Jittered&, int32_t, int32_t, double, double)>& pick) {
  auto copies = settledCopies(boundary, threads);
  const Jittered& a = copies.first;
  const auto leftOut = [&](int32_t k) {  // by the listed copy's lists
    for (const NearPairs& near : copies.second.neighbors.near)
      if (std::count(near.pairs.begin(), near.pairs.end(), k) > 0) return false;
    return true;
  };
  const Jump jump = findJump(a, [&](int32_t i, int32_t k, double dx, double dy) {
    return leftOut(k) ? pick(a, i, k, dx, dy) : 0;
  });
  ASSERT_GE(jump.disk, 0) << "no left-out pair to jump onto";
  expectCaught(copies, threads, [&](Jittered& j) {
    j.state.p.x[jump.disk] += jump.dx, j.state.p.y[jump.disk] += jump.dy;
  });
}

// How far to narrow the box along x for the first pair across the x seam to overlap by 1e-3
// (from the state, not a fixed step: another compiler's rounding settles other gaps).
double narrowingThatCloses(const Jittered& a) {
  const NeighborList& nl = a.neighbors;
  const Particles& p = a.state.p;
  double best = INFINITY;
  for (int32_t i = 0; i + 1 < static_cast<int32_t>(nl.start.size()); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (pk.image == 0 || pk.imageY != 0 || pk.fn > 0) continue;
      const int32_t j = pk.partner;
      const double dx = p.x[j] - p.x[i] + pk.image * a.state.Lx, dy = p.y[j] - p.y[i];
      const double reach = p.R[i] + p.R[j] - 1e-3;
      // Narrowing by d moves the image by -image d: closer where image dx > 0.
      if (pk.image * dx <= 0 || reach * reach <= dy * dy) continue;
      best = std::min(best, std::abs(dx) - std::sqrt(reach * reach - dy * dy));
    }
  return best;
}

int rowOf(const NeighborList& nl, int32_t disk) {
  return static_cast<int>(std::upper_bound(nl.rowStart.begin(), nl.rowStart.end(), disk) -
                          nl.rowStart.begin()) -
         1;
}

TEST(PairPasses, NearPairsAreListedAgainBeforeALeftOutPairTouches) {
  {
    SCOPED_TRACE("a disk jumps onto a neighbour");
    expectJumpCaught(BoundaryKind::Walls, 1,
                     [](const Jittered&, int32_t, int32_t, double, double) { return 1; });
  }
  {
    SCOPED_TRACE("a disk jumps straight down onto a neighbour");
    expectJumpCaught(BoundaryKind::Walls, 1,
                     [](const Jittered&, int32_t, int32_t, double dx, double dy) {
                       return std::abs(dx) < 0.1 * std::abs(dy) ? 2 : 0;
                     });
  }
  {
    // Two threads: the lower rows' list must watch the row above its own, the upper thread's.
    SCOPED_TRACE("a disk of the upper thread's first row jumps onto the lower thread's");
    expectJumpCaught(
        BoundaryKind::Walls, 2, [](const Jittered& a, int32_t i, int32_t k, double, double) {
          const NeighborList& nl = a.neighbors;
          const int boundary = rowShare(static_cast<int>(nl.rows()), 1, 2).end;
          return rowOf(nl, i) == boundary - 1 && rowOf(nl, nl.pairs[k].partner) == boundary ? 2 : 0;
        });
  }
  {
    // The upper thread's top row reaches row 0 across the seam, the lower thread's rows.
    SCOPED_TRACE("a disk of row 0 jumps onto the top row across the sheared seam");
    expectJumpCaught(
        BoundaryKind::LeesEdwards, 2, [](const Jittered& a, int32_t, int32_t k, double, double) {
          const NeighborList& nl = a.neighbors;
          return nl.pairs[k].imageY != 0 && rowOf(nl, nl.pairs[k].partner) == 0 ? 2 : 0;
        });
  }
  {
    // The jump's contact is made by a per-disk pass, then the disk jumps back: the list did
    // not see that pass, so it is listed again and holds the contact, which the pass opens.
    SCOPED_TRACE("a contact made in a pass the list did not see");
    auto copies = settledCopies(BoundaryKind::Walls, 1);
    const Jump jump = findJump(copies.first, [](int32_t, int32_t, double, double) { return 1; });
    ASSERT_GE(jump.disk, 0);
    for (Jittered* j : {&copies.first, &copies.second}) {
      j->state.p.x[jump.disk] += jump.dx, j->state.p.y[jump.disk] += jump.dy;
      forcePass(*j, PairPass::PerDisk);
      j->state.p.x[jump.disk] -= jump.dx, j->state.p.y[jump.disk] -= jump.dy;
    }
    expectCaught(
        copies, 1, [](Jittered&) {}, false);
  }
  {
    SCOPED_TRACE("the sheared seam slides by 0.1 D, no disk moving");
    expectCaught(settledCopies(BoundaryKind::LeesEdwards, 1), 1,
                 [](Jittered& j) { j.state.walls.topShift += 0.1; });
  }
  {
    SCOPED_TRACE("the box narrows along x until a pair across the x seam touches");
    auto copies = settledCopies(BoundaryKind::Walls, 1);
    const double by = narrowingThatCloses(copies.first);
    ASSERT_GT(by, 0.0);
    ASSERT_LT(by, 0.5 * copies.first.neighbors.skin) << "within the neighbour list's reach";
    expectCaught(copies, 1, [by](Jittered& j) { j.state.Lx -= by; });
  }
  {
    SCOPED_TRACE("the Lees-Edwards box narrows by 0.05 D");
    expectCaught(settledCopies(BoundaryKind::LeesEdwards, 1), 1,
                 [](Jittered& j) { j.state.walls.yTop -= 0.05; });
  }
  {
    // The per-disk kernel takes the NaN disk's every pair as touching and spreads NaN to its
    // partners; so does the listed one, from a list made again.
    SCOPED_TRACE("a disk's position turns NaN");
    expectCaught(
        settledCopies(BoundaryKind::Walls, 1), 1,
        [](Jittered& j) {
          for (size_t i = 0; i < j.state.p.size(); ++i)
            if (j.state.p.isFree(i)) {
              j.state.p.x[i] = NAN;
              break;
            }
        },
        false);
  }
  {
    SCOPED_TRACE("an affine shear of 0.05");
    expectCaught(settledCopies(BoundaryKind::Walls, 1), 1, [](Jittered& j) {
      for (size_t i = 0; i < j.state.p.size(); ++i) j.state.p.x[i] += 0.05 * j.state.p.y[i];
      j.state.strain += 0.05;
    });
  }
}

}  // namespace
}  // namespace shearlab
