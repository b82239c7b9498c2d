// The inertial mode (integrator "inertial", docs/physics.md "Inertial dynamics"): restitution
// of a binary collision, energy conservation without drag and damping, the per-step energy
// identity under shear, the overdamped limit St -> 0, scene validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/io/preset.h"
#include "engine/physics/inertia.h"
#include "engine/physics/inertial_integrator.h"
#include "engine/physics/rng.h"
#include "preset_errors.h"
#include "test_support.h"

namespace shearlab {
namespace {

Scene inertialScene(double density, double restitution, int64_t N = 150, double strain = 2.0) {
  Scene sc = testing::quickScene(N, 0.5, 0.05, strain);
  sc.integrator = IntegratorKind::Inertial;
  sc.density = density;
  sc.restitution = restitution;
  return sc;
}

// Two equal disks meet head-on with no drag: e = -(normal relative velocity after) / (before).
double measuredRestitution(double e) {
  State s = testing::placeDisks({{10.0, 5.0, 0.5}, {11.005, 5.0, 0.5}});
  s.p.vx[0] = 0.5, s.p.vx[1] = -0.5;
  const ContactLaw law{1000, 500, 0.0};
  NeighborList nl;
  nl.rebuild(s, 0.3, false);
  InertialExplicit step;
  step.setMaterial({1.0, e, 0.0});
  // Collision time pi sqrt(m_eff / k_n) ~ 0.062: dt resolves it with ~3000 steps.
  StepInputs in;
  in.dt = 2e-5;
  in.law = law;
  in.previousValid = true;
  const auto relative = [&] {
    const size_t a = testing::indexOf(s, 0), b = testing::indexOf(s, 1);
    return s.p.vx[b] - s.p.vx[a];
  };
  const double before = relative();
  bool touched = false;
  for (int k = 0; k < 20000; ++k) {
    step.step(s, nl, nullptr, in);
    const bool touching = nl.pairs.size() > 0 && nl.pairs[0].fn > 0;
    touched = touched || touching;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  return -relative() / before;
}

TEST(Inertial, HeadOnCollisionRestitutionMatchesWithinOnePercent) {
  for (double e : {0.3, 0.7, 0.95}) {
    const double measured = measuredRestitution(e);
    EXPECT_NEAR(measured / e, 1.0, 0.01) << "e " << e << " measured " << measured;
  }
  EXPECT_NEAR(measuredRestitution(1.0), 1.0, 1e-3) << "no dashpot: elastic";
}

TEST(Inertial, DampingFormulaIsTheHarmonicOscillatorOne) {
  // e = exp(-zeta pi / sqrt(1 - zeta^2)) inverted.
  for (double e : {0.1, 0.5, 0.9}) {
    const double z = dampingRatio(e);
    EXPECT_NEAR(std::exp(-z * M_PI / std::sqrt(1 - z * z)), e, 1e-12);
  }
  EXPECT_EQ(dampingRatio(1.0), 0.0);
  EXPECT_DOUBLE_EQ(reducedMass(2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(reducedMass(2.0, 0.0), 2.0) << "a wall grain is infinitely heavy";
}

// Kinetic + normal elastic energy of a packing between walls held at rest.
double totalEnergy(const State& s, const NeighborList& nl, double density, double kn) {
  double e = testing::normalElasticEnergy(nl, kn);
  for (size_t i = 0; i < s.p.size(); ++i)
    if (s.p.isFree(i))
      e += 0.5 * diskMass(density, s.p.R[i]) * (s.p.vx[i] * s.p.vx[i] + s.p.vy[i] * s.p.vy[i]);
  return e;
}

TEST(Inertial, EnergyIsConservedWithoutDragAndDamping) {
  // 60 frictionless disks between resting walls, random velocities, e = 1, drag off: the total
  // energy stays within 0.5% over many collisions (leapfrog: bounded, no drift).
  Scene sc = testing::quickScene(60, 0.0, 0.05);
  Simulation sim(sc);
  sim.finishPreparation();
  State s = sim.state();
  NeighborList nl = sim.neighbors();
  RoughWalls walls(kPressure);
  walls.reindex(s);
  const double density = 1.0;
  Rng rng(7);
  for (size_t i = 0; i < s.p.size(); ++i)
    if (s.p.isFree(i)) s.p.vx[i] = rng.uniform(-1, 1), s.p.vy[i] = rng.uniform(-1, 1);
  InertialExplicit step;
  step.setMaterial({density, 1.0, 0.0});
  StepInputs in;
  in.dt = 2e-4;  // ~300 steps per collision
  in.law = ContactLaw{sc.kn(), sc.kt(), 0.0};
  in.previousValid = true;
  in.holdTopWall = true;  // both walls at rest: no power in
  double maxDisp2 = 0;
  const double e0 = totalEnergy(s, nl, density, sc.kn());
  double worst = 0;
  int64_t contactsMade = 0;
  for (int k = 0; k < 20000; ++k) {
    if (nl.stale(maxDisp2, 0.0, s.time)) nl.rebuild(s, 0.3, false), walls.reindex(s);
    const StepRecord r = step.step(s, nl, &walls, in);
    maxDisp2 = r.maxDisp2;
    EXPECT_EQ(r.P_ext, 0.0);
    if (k % 100 == 0) {
      worst = std::max(worst, std::abs(totalEnergy(s, nl, density, sc.kn()) / e0 - 1));
      for (const PairState& pk : nl.pairs) contactsMade += pk.fn > 0;
    }
  }
  EXPECT_GT(contactsMade, 2000) << "the disks must collide many times";
  EXPECT_LT(worst, 5e-3) << "relative energy change";
}

TEST(Inertial, EnergyIdentityHoldsAtEveryShearStep) {
  // P_ext = D_visc + D_cont + D_coll + dE_kin/dt + D_int with this step's numbers (D_int: the
  // leapfrog's sum m dV^2 / (2 dt)), to rounding.
  for (double mu : {0.0, 0.5}) {
    Scene sc = inertialScene(20.0, 0.5);
    sc.mu_p = mu;
    Simulation sim(sc);
    sim.finishPreparation();
    sim.advance(200);
    for (int k = 0; k < 300; ++k) {
      sim.advance(1);
      const StepRecord& r = sim.lastStep();
      const ContactPower c = sim.lastStepContactPower();
      const double kin = r.kineticChange / sim.dt();
      const double scale = std::abs(r.P_ext) + std::abs(r.D_visc) + std::abs(c.normal) +
                           std::abs(c.sliding) + std::abs(r.D_coll) + std::abs(kin) + r.D_int;
      ASSERT_GT(r.D_coll, 0.0) << "dashpots dissipate";
      ASSERT_NEAR((r.P_ext - r.D_visc - c.total() - r.D_coll - kin - r.D_int) / scale, 0.0, 1e-10)
          << "mu_p " << mu << " step " << k;
    }
  }
}

TEST(Inertial, SampledBalanceClosesAndLogsInertialNumbers) {
  // Each sample's energy_residual is |P_ext - D_visc - D_slid - D_roll - D_coll - dE_kin/dt| /
  // P_ext, i.e. what the per-step identity leaves: |D_normal + D_int| / P_ext (the scheme's
  // elastic energy change, large within one 0.05-strain sample in a transient). Summed over
  // the second strain it closes within 2%.
  Scene sc = inertialScene(200.0, 0.5, 150, 2.0);
  sc.preshear_strain = 0.2;
  Simulation sim(sc);
  sim.finishPreparation();
  while (!sim.done()) sim.advance(1000);
  ASSERT_GT(sim.samples().size(), 30u);
  double P = 0, rest = 0;
  size_t loaded = 0;
  for (const Sample& smp : sim.samples()) {
    // A sample may see the top wall lose its grains for a while (p = P_ext = 0, I infinite):
    // a transient of the start, skipped here.
    if (smp.preshear || !(smp.p > 0)) continue;
    ++loaded;
    // (P_ext itself may dip below zero in a sample: the disks' kinetic energy can push the top
    // wall back.)
    const double expected = std::abs(smp.D_normal + smp.D_int) / smp.P_ext;
    EXPECT_NEAR(smp.energy_residual, expected, 1e-9 * (1 + std::abs(expected)))
        << "strain " << smp.strain;
    EXPECT_NEAR(smp.I, smp.gamma_dot * std::sqrt(sc.density / smp.p), 1e-12);
    EXPECT_NEAR(smp.St, smp.I * smp.I / smp.J, 1e-12);
    EXPECT_GT(smp.E_kin, smp.E_kin_na);
    EXPECT_GT(smp.D_coll, 0.0);
    if (smp.strain <= 1.0) continue;
    P += smp.P_ext;
    rest += smp.P_ext - smp.D_visc - smp.D_slid - smp.D_roll - smp.D_coll - smp.dEkin_dt;
  }
  EXPECT_GT(loaded, 25u);
  EXPECT_LT(std::abs(rest) / P, 0.02) << "P " << P << " rest " << rest;
  Simulation overdamped(testing::quickScene(150, 0.5, 0.05, 0.2));
  overdamped.finishPreparation();
  while (!overdamped.done()) overdamped.advance(1000);
  for (const Sample& smp : overdamped.samples())
    EXPECT_TRUE(std::isnan(smp.St) && std::isnan(smp.D_coll) && std::isnan(smp.E_kin))
        << "inertial fields are null in overdamped runs";
}

// Prepared, one sample taken, and half the next sampling interval stepped.
void halfwayThroughAnInterval(Simulation& sim) {
  sim.finishPreparation();
  while (!sim.sampleDue()) sim.step();
  sim.takeSample();
  for (int64_t k = 0; k < sim.scene().stepsPerSample() / 2; ++k) sim.step();
}

TEST(Inertial, SampleBalanceClosesAcrossALiveTimeStepEdit) {
  // dt_factor halved halfway through a sampling interval: that sample's dE_kin/dt is the mean
  // of each step's kinetic energy change over its own dt, like the powers beside it, so the
  // whole balance still closes to rounding (over the new dt alone, the first half's kinetic
  // energy change would count twice).
  Scene sc = inertialScene(20.0, 0.5, 150, 1.0);
  Simulation sim(sc);
  halfwayThroughAnInterval(sim);
  ASSERT_FALSE(sim.sampleDue());
  Scene finer = sc;
  finer.dt_factor = sc.dt_factor / 2;
  sim.changeParameters(finer);
  while (!sim.sampleDue()) sim.step();
  const Sample& s = sim.takeSample();
  EXPECT_GT(std::abs(s.dEkin_dt), 1e-6 * testing::inertialSampleScale(s))
      << "the kinetic energy must change";
  EXPECT_NEAR(testing::inertialSampleImbalance(s), 0.0, 1e-10);
}

TEST(Inertial, AFormat7StateIsConvertedAndSamplesAlike) {
  // Format 7 stored the interval's summed kinetic energy change, format 8 the sum of each
  // change over its step's dt. The same state written both ways gives the same next sample.
  Scene sc = inertialScene(20.0, 0.5, 150, 1.0);
  Simulation sim(sc);
  halfwayThroughAnInterval(sim);
  const double rate = sim.intervalSums().kineticRate;
  ASSERT_NE(rate, 0.0);
  BinaryWriter w;
  sim.save(w);
  const std::vector<char> format8 = w.bytes();
  std::vector<char> format7 = format8;
  // The sum's bytes, found by value (once), become format 7's; then the format number.
  const double change = rate * sc.dt();
  size_t found = 0, at = 0;
  for (size_t k = 0; k + sizeof rate <= format7.size(); ++k)
    if (std::memcmp(&format7[k], &rate, sizeof rate) == 0) ++found, at = k;
  ASSERT_EQ(found, 1u);
  std::memcpy(&format7[at], &change, sizeof change);
  const uint32_t seven = 7;
  std::memcpy(format7.data(), &seven, sizeof seven);
  const auto nextSample = [&](const std::vector<char>& bytes) {
    BinaryReader in(bytes.data(), bytes.size());
    auto restored = Simulation::restore(sc, in, 1);
    while (!restored->sampleDue()) restored->step();
    return restored->takeSample();
  };
  const Sample s8 = nextSample(format8), s7 = nextSample(format7);
  ASSERT_NE(s8.dEkin_dt, 0.0);
  EXPECT_NEAR(s7.dEkin_dt, s8.dEkin_dt, 1e-12 * std::abs(s8.dEkin_dt));
  EXPECT_EQ(s7.P_ext, s8.P_ext) << "the rest of the state read alike";
  EXPECT_EQ(s7.E_kin, s8.E_kin);
}

TEST(Inertial, TinyStokesNumberFollowsTheOverdampedTrajectory) {
  // St = rho J = 5e-8: the implicit drag makes the step the overdamped one up to
  // m / (c_d dt) ~ 5e-6 and the dashpot ~ sqrt(m k_n) / c_d ~ 1e-3 of the contact force. Over
  // 0.2 strain (~1000 steps) positions agree to 1e-4 D and each sample's mu to 1%.
  Scene over = testing::quickScene(150, 0.5, 0.05, 0.2);
  Scene in = inertialScene(1e-6, 0.5, 150, 0.2);
  Simulation a(over), b(in);
  a.finishPreparation();
  b.finishPreparation();
  ASSERT_EQ(a.state().p.x, b.state().p.x) << "the preparation is the overdamped one";
  while (!a.done()) a.advance(1000);
  while (!b.done()) b.advance(1000);
  double worst = 0;
  for (size_t i = 0; i < a.state().p.size(); ++i)
    worst = std::max({worst, std::abs(a.state().p.x[i] - b.state().p.x[i]),
                      std::abs(a.state().p.y[i] - b.state().p.y[i])});
  EXPECT_LT(worst, 1e-4);
  ASSERT_EQ(a.samples().size(), b.samples().size());
  for (size_t k = 0; k < a.samples().size(); ++k)
    EXPECT_NEAR(b.samples()[k].mu, a.samples()[k].mu, 0.01 * std::abs(a.samples()[k].mu))
        << "sample " << k;
}

TEST(Inertial, BadDensityOrRestitutionNamesTheFieldAndRange) {
  std::string m = presetErrorOf(R"({"integrator": "inertial", "restitution": 1.5})");
  EXPECT_NE(m.find("field 'restitution' must be a number in (0, 1], got 1.5"), std::string::npos)
      << m;
  m = presetErrorOf(R"({"integrator": "inertial", "restitution": 0})");
  EXPECT_NE(m.find("field 'restitution' must be a number in (0, 1]"), std::string::npos) << m;
  m = presetErrorOf(R"({"integrator": "inertial", "density": -2})");
  EXPECT_NE(m.find("field 'density' must be a number in (0, 1000000000], got -2"),
            std::string::npos)
      << m;
  m = presetErrorOf(R"({"density": 100})");
  EXPECT_NE(m.find("'density'"), std::string::npos) << m;
  EXPECT_NE(m.find("only with integrator \"inertial\""), std::string::npos) << m;
  EXPECT_EQ(presetErrorOf(R"({"integrator": "inertial", "density": 100, "restitution": 0.9})"), "");
}

TEST(Inertial, NewFieldsLeaveOverdampedHashesAlone) {
  // density and restitution are hashed only when set (like schedule): a scene written before
  // they existed (no such keys) hashes as before; inertial scenes tell their densities apart.
  // (Test.Regression pins the regression scene's hash from before the inertial mode.)
  const Scene plain;
  nlohmann::json j = sceneToJson(plain);
  j.erase("name");
  j.erase("density");
  j.erase("restitution");
  EXPECT_EQ(sceneHash(sceneFromJson(j, "older")), sceneHash(plain));
  Scene a = plain, b = plain;
  a.integrator = b.integrator = IntegratorKind::Inertial;
  b.density = 50;
  EXPECT_NE(sceneHash(a), sceneHash(plain));
  EXPECT_NE(sceneHash(a), sceneHash(b));
}

}  // namespace
}  // namespace shearlab
