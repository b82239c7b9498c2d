// The explicit step moves each cell row inside the force pass, as soon as no pair still to be
// computed reads the row (engine/physics/contacts.h). A row moved too early would change the
// forces of the pairs that read it after, so these tests compare the stored forces with a
// force pass over the unmoved packing, and the one-pass step with the two-pass one.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "engine/physics/boundaries.h"
#include "engine/physics/integrators.h"
#include "engine/physics/lees_edwards.h"
#include "test_support.h"

namespace shearlab {
namespace {

// Frictional packings a little into their shear: contacts in touch, sliding and rolling;
// between rough walls, or in a Lees-Edwards box (whose top row's pairs read row 0).
const Simulation& packing(BoundaryKind boundary) {
  auto make = [](BoundaryKind b) {
    Scene sc = testing::quickScene(600, 0.5, 0.05, 1.0);
    sc.boundary = b;
    auto* s = new Simulation(sc);
    s->finishPreparation();
    while (s->inPreshear()) s->step();
    for (int k = 0; k < 200; ++k) s->step();
    return s;
  };
  static const Simulation* walls = make(BoundaryKind::Walls);
  static const Simulation* bulk = make(BoundaryKind::LeesEdwards);
  return boundary == BoundaryKind::Walls ? *walls : *bulk;
}
const Simulation& shearedPacking() {
  return packing(BoundaryKind::Walls);
}

// The shear step's inputs without the barostat, so that the step moves its rows in the pass.
StepInputs shearInputs(const Simulation& sim, int threads) {
  StepInputs in;
  in.dt = sim.scene().dt();
  in.gammaDot = sim.scene().gammaDot();
  in.law = sim.contactLaw();
  in.previousValid = true;
  in.threads = threads;
  return in;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

struct Stepped {
  State s;
  NeighborList nl;
  StepRecord rec;
};

Stepped stepOnce(const Simulation& sim, const StepInputs& in) {
  Stepped out{sim.state(), sim.neighbors(), {}};
  const ContactLaw law = sim.contactLaw();
  RoughWalls walls(kPressure);
  LeesEdwards box(kPressure, &out.nl, &law);
  Boundary& boundary = sim.scene().boundary == BoundaryKind::Walls ? static_cast<Boundary&>(walls)
                                                                   : static_cast<Boundary&>(box);
  boundary.reindex(out.s);
  out.rec = OverdampedExplicit().step(out.s, out.nl, &boundary, in);
  return out;
}

class ExplicitStepIn : public ::testing::TestWithParam<BoundaryKind> {};

TEST_P(ExplicitStepIn, RowsMovedDuringTheForcePassSeeTheUnmovedPacking) {
  const Simulation& sim = packing(GetParam());
  const size_t rows = sim.neighbors().rows();
  ASSERT_GT(rows, 6u) << "too few rows to split among threads";
  if (GetParam() == BoundaryKind::LeesEdwards) {  // the seam must be in use
    size_t seam = 0;
    for (const PairState& pk : sim.neighbors().pairs) seam += pk.imageY != 0 && pk.fn > 0;
    ASSERT_GT(seam, 0u);
  }
  State ref = sim.state();
  NeighborList refList = sim.neighbors();
  ContactPower ignored;
  computeContactForces(ref, refList, sim.contactLaw(), sim.scene().dt(), true, ignored, 1);
  const Particles& before = sim.state().p;
  const Stepped one = stepOnce(sim, shearInputs(sim, 1));
  // More threads than cores, and more than rows: members with one row or none.
  for (int threads : {1, 2, 3, 5, static_cast<int>(rows) + 2}) {
    SCOPED_TRACE(threads);
    const StepInputs in = shearInputs(sim, threads);
    const Stepped b = stepOnce(sim, in);
    EXPECT_TRUE(sameBits(b.s.p.fx, ref.p.fx));
    EXPECT_TRUE(sameBits(b.s.p.fy, ref.p.fy));
    EXPECT_TRUE(sameBits(b.s.p.tq, ref.p.tq));
    size_t moved = 0;
    for (size_t i = 0; i < before.size(); ++i) {
      if (!before.isFree(i)) continue;
      // V = V^a + F / (eta0 c_d), from the forces of the unmoved packing.
      const double vx = in.gammaDot * (before.y[i] - sim.state().walls.yBottom) +
                        ref.p.fx[i] / translationalDrag();
      const double vy = ref.p.fy[i] / translationalDrag();
      EXPECT_NEAR(b.s.p.x[i], before.x[i] + vx * in.dt, 1e-12) << "disk " << i;
      EXPECT_NEAR(b.s.p.y[i], before.y[i] + vy * in.dt, 1e-12) << "disk " << i;
      moved += b.s.p.x[i] != before.x[i];
    }
    EXPECT_GT(moved, before.size() / 2);
    // And the same bits as on one thread.
    for (auto member : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::w,
                        &Particles::theta})
      EXPECT_TRUE(sameBits(b.s.p.*member, one.s.p.*member));
    EXPECT_EQ(b.rec.D_visc, one.rec.D_visc);
    EXPECT_EQ(b.rec.P_ext, one.rec.P_ext);
    EXPECT_EQ(b.rec.previousContacts.total(), one.rec.previousContacts.total());
  }
}

INSTANTIATE_TEST_SUITE_P(Boundaries, ExplicitStepIn,
                         ::testing::Values(BoundaryKind::Walls, BoundaryKind::LeesEdwards),
                         [](const auto& info) {
                           return info.param == BoundaryKind::Walls ? std::string("RoughWalls")
                                                                    : std::string("LeesEdwards");
                         });

// A gravity field of zero changes no force, but it makes the step sum the forces before it
// moves any row (sedimentation adds to them): the two orders must give the same bits.
TEST(ExplicitStep, MovingRowsInTheForcePassGivesTheBitsOfASeparatePass) {
  const Simulation& sim = shearedPacking();
  const Sedimentation noField{};
  for (int threads : {1, 2, 3}) {
    for (double cap : {0.0, 1e-6}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads, cap " << cap);
      StepInputs in = shearInputs(sim, threads);
      in.maxDisplacement = cap;
      const Stepped fused = stepOnce(sim, in);
      in.sedimentation = &noField;
      const Stepped separate = stepOnce(sim, in);
      for (auto member :
           {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::w,
            &Particles::theta, &Particles::fx, &Particles::fy, &Particles::tq})
        EXPECT_TRUE(sameBits(fused.s.p.*member, separate.s.p.*member));
      EXPECT_EQ(fused.rec.D_visc, separate.rec.D_visc);
      EXPECT_EQ(fused.rec.P_ext, separate.rec.P_ext);
      EXPECT_EQ(fused.rec.maxDisp2, separate.rec.maxDisp2);
      EXPECT_EQ(fused.rec.maxSpeed, separate.rec.maxSpeed);
      EXPECT_EQ(fused.s.walls.yTop, separate.s.walls.yTop);
      EXPECT_EQ(fused.rec.walls.topY, separate.rec.walls.topY);
      EXPECT_EQ(fused.rec.walls.bottomX, separate.rec.walls.bottomX);
      EXPECT_EQ(fused.rec.previousContacts.total(), separate.rec.previousContacts.total());
      EXPECT_NE(fused.rec.P_ext, 0.0);
    }
  }
}

// The top wall's grains are moved from the boundary's list: one not refreshed after the
// particles were re-sorted must stop the step, not move other grains at the wall's speed.
TEST(ExplicitStep, AWallListOlderThanTheParticleOrderIsRefused) {
  const Simulation& sim = shearedPacking();
  State s = sim.state();
  NeighborList nl = sim.neighbors();
  RoughWalls walls(kPressure);
  walls.reindex(s);
  // Re-sort the particles (a rebuild on shuffled positions) without telling the walls.
  std::vector<int32_t> reversed(s.p.size());
  for (size_t k = 0; k < reversed.size(); ++k)
    reversed[k] = static_cast<int32_t>(reversed.size() - 1 - k);
  s.p.permute(reversed);
  nl.rebuild(s, sim.scene().skin, true);
  try {
    OverdampedExplicit().step(s, nl, &walls, shearInputs(sim, 1));
    FAIL() << "a stale wall list was used";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("stale"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shearlab
