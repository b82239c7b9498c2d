// Numerical guards (engine/guards.*): each fault is injected into a healthy sheared state
// through stateForFaultInjection() and must be diagnosed with what went wrong, which disk or
// contact, and the step and strain. End to end, the binary stops such a run with exit code 3
// after flushing its log and names the last good checkpoint.
#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "cli_support.h"
#include "engine/io/checkpoint.h"
#include "engine/io/observable_log.h"
#include "engine/io/preset.h"
#include "engine/physics/drag.h"
#include "engine/physics/inertia.h"
#include "engine/run/guards.h"
#include "engine/version.h"
#include "test_support.h"

namespace shearlab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Simulation sheared(double mu = 0.5) {
  Scene s = testing::quickScene(150, mu, 0.02, 1.0);
  s.preshear_strain = 0;  // the model's own top wall, whose mode the stability check covers
  Simulation sim(s);
  sim.finishPreparation();
  sim.advance(600);
  return sim;
}

bool contains(const std::optional<std::string>& m, const std::string& part) {
  return m && m->find(part) != std::string::npos;
}

size_t freeDisk(const Simulation& sim, int32_t id) {
  const size_t i = testing::indexOf(sim.state(), id);
  EXPECT_TRUE(sim.state().p.isFree(i)) << "disk " << id << " is a wall grain";
  return i;
}

TEST(Guards, HealthyShearPassesEveryGuard) {
  Simulation sim = sheared();
  EXPECT_FALSE(checkStep(sim));
  EXPECT_FALSE(checkState(sim));
  EXPECT_FALSE(checkStability(sim));
}

TEST(Guards, NonFinitePositionVelocityAndForceNameTheDiskStepAndStrain) {
  struct Fault {
    const char* what;
    std::vector<double> Particles::*field;
    double value;
  };
  for (const Fault& f :
       {Fault{"position", &Particles::x, kNaN}, Fault{"position", &Particles::y, kInf},
        Fault{"velocity", &Particles::vx, kNaN}, Fault{"velocity", &Particles::w, -kInf},
        Fault{"force", &Particles::fy, kNaN}, Fault{"force", &Particles::tq, kNaN}}) {
    Simulation sim = sheared();
    const size_t i = freeDisk(sim, 42);
    (sim.stateForFaultInjection().p.*f.field)[i] = f.value;
    const auto m = checkState(sim);
    EXPECT_TRUE(contains(m, std::string("disk 42 has a non-finite ") + f.what)) << m.value_or("");
    EXPECT_TRUE(contains(m, "at shear step 600 (strain ")) << m.value_or("");
  }
}

TEST(Guards, NaNInjectedMidRunIsCaughtByTheCheapGuardAtTheNextStep) {
  // A NaN velocity enters the next step through the springs and the contact power: the
  // per-step guard (finite sums only) sees it at once and the full scan names a disk.
  Simulation sim = sheared();
  size_t i = 0;
  const NeighborList& nl = sim.neighbors();
  while (
      !(sim.state().p.isFree(i) && nl.start[i + 1] > nl.start[i] && nl.pairs[nl.start[i]].fn > 0))
    ++i;  // a free disk with a contact
  sim.stateForFaultInjection().p.vx[i] = kNaN;
  sim.step();
  const auto m = checkStep(sim);
  EXPECT_TRUE(contains(m, "non-finite")) << m.value_or("");
  EXPECT_TRUE(contains(m, "at shear step 601")) << m.value_or("");
}

TEST(Guards, NonFiniteWallIsDiagnosedByBothGuards) {
  for (double WallState::*field : {&WallState::yTop, &WallState::topVy}) {
    Simulation sim = sheared();
    sim.stateForFaultInjection().walls.*field = kNaN;
    EXPECT_TRUE(contains(checkState(sim), "the walls have a non-finite state"));
    EXPECT_TRUE(contains(checkStep(sim), "the walls have a non-finite state"));
  }
}

TEST(Guards, OverlapBeyondTheBoundNamesBothDisks) {
  Simulation sim = sheared();
  // Push a free disk deep into a free neighbour it touches: h = 0.4 (R_i + R_j).
  const NeighborList& nl = sim.neighbors();
  State& s = sim.stateForFaultInjection();
  size_t i = 0, j = 0;
  int8_t image = 0;
  for (size_t a = 0; a + 1 < nl.start.size() && j == 0; ++a)
    for (int32_t k = nl.start[a]; k < nl.start[a + 1]; ++k)
      if (nl.pairs[k].fn > 0 && s.p.isFree(a) && s.p.isFree(nl.pairs[k].partner)) {
        i = a, j = static_cast<size_t>(nl.pairs[k].partner), image = nl.pairs[k].image;
        break;
      }
  ASSERT_NE(j, 0u);
  const double dx = s.p.x[j] - s.p.x[i] + image * s.Lx, dy = s.p.y[j] - s.p.y[i];
  const double scale = 0.6 * (s.p.R[i] + s.p.R[j]) / std::hypot(dx, dy);
  s.p.x[j] = s.p.x[i] + scale * dx - image * s.Lx;
  s.p.y[j] = s.p.y[i] + scale * dy;
  sim.step();
  EXPECT_FALSE(checkStep(sim)) << "finite: the cheap guard has nothing to see";
  const auto m = checkState(sim);
  ASSERT_TRUE(contains(m, "exceeds max_overlap = 0.1")) << m.value_or("");
  EXPECT_TRUE(
      contains(m, "disks " + std::to_string(s.p.id[i]) + " and " + std::to_string(s.p.id[j])) ||
      contains(m, "disks " + std::to_string(s.p.id[j]) + " and " + std::to_string(s.p.id[i])))
      << *m;
  EXPECT_TRUE(contains(m, "at shear step 601")) << *m;
  EXPECT_TRUE(contains(m, "The step is stable")) << "a force problem, not a time-step one: " << *m;
}

TEST(Guards, OverlapBoundIsTheScenesMaxOverlap) {
  Simulation sim = sheared();
  Scene strict = sim.scene();
  strict.max_overlap = 1e-4;  // below the overlaps this packing carries
  sim.changeParameters(strict);
  EXPECT_TRUE(contains(checkState(sim), "exceeds max_overlap = 0.0001"));
}

TEST(Guards, WallRunawayAndEscapedDisksAreDiagnosed) {
  {
    Simulation sim = sheared();
    sim.stateForFaultInjection().walls.yTop += 1000;
    EXPECT_TRUE(contains(checkState(sim), "wall runaway: the gap H = "));
  }
  {
    Simulation sim = sheared();
    WallState& w = sim.stateForFaultInjection().walls;
    w.yTop = w.yBottom + 0.1 * w.gap();  // collapsed
    EXPECT_TRUE(contains(checkState(sim), "wall runaway"));
  }
  {
    Simulation sim = sheared();
    State& s = sim.stateForFaultInjection();
    s.p.y[freeDisk(sim, 5)] = s.walls.yTop + 10;
    EXPECT_TRUE(contains(checkState(sim), "disk 5 escaped through a wall"));
  }
  {
    // Just past the top wall's outermost grain is out, although still close to the wall line
    // (how disks that squeezed through a one-grain wall sat; docs/reliability.md).
    Simulation sim = sheared();
    State& s = sim.stateForFaultInjection();
    const double outer = s.p.heightRange(Kind::TopWall).value().second;
    ASSERT_LT(outer + 0.3, s.walls.yTop + 2) << "the old bound would have caught this anyway";
    s.p.y[freeDisk(sim, 7)] = outer + 0.3;
    EXPECT_TRUE(contains(checkState(sim), "disk 7 escaped through a wall"));
  }
}

TEST(Guards, PreparationToleratesLargeOverlapsButNotNaN) {
  Scene sc = testing::quickScene(150, 0.5, 0.02);
  sc.initial_layout = InitialLayout::Random;
  sc.initial_phi = 0.9;
  Simulation sim(sc);
  sim.advance(5);
  ASSERT_EQ(sim.phase(), Phase::Relax);
  double worst = 0;
  for (const PairState& pk : sim.neighbors().pairs) worst = std::max(worst, pk.fn / sc.kn());
  ASSERT_GT(worst, sc.max_overlap) << "the start must overlap beyond the bound";
  EXPECT_FALSE(checkState(sim)) << "overlaps are what relaxation removes";
  sim.stateForFaultInjection().p.vy[testing::indexOf(sim.state(), 3)] = kNaN;
  EXPECT_TRUE(contains(checkState(sim), "at preparation step 5 (relax)"));
}

// The stiffness of the linearised step, assembled independently as a dense matrix: k_n along
// each normal, k_t along the tangent (with the contact-point lever arms) for rolling contacts,
// the top wall's height as one more degree of freedom. In the inertial step each disk's drags
// gain 2 m / dt and 2 I / dt, and a contact between free disks 2 c_n / dt from its dashpot.
double denseDtLambdaMax(const Simulation& sim, bool dashpots = true) {
  const State& s = sim.state();
  const Particles& p = s.p;
  const NeighborList& nl = sim.neighbors();
  const ContactLaw& law = sim.contactLaw();
  const Scene& sc = sim.scene();
  const double rho = sc.inertial() ? sc.density : 0.0, dt = sim.dt();
  const double zeta = sc.inertial() && dashpots ? dampingRatio(sc.restitution) : 0.0;
  const int n = static_cast<int>(p.size()), wall = 3 * n;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n + 1, 3 * n + 1);
  Eigen::VectorXd drag = Eigen::VectorXd::Ones(3 * n + 1);
  auto yDof = [&](int a) {
    return p.kind[a] == static_cast<uint8_t>(Kind::TopWall) ? wall : 3 * a + 1;
  };
  auto movable = [&](int dof) {
    if (dof == wall) return true;
    return p.isFree(dof / 3) && (dof % 3 < 2 || law.friction());
  };
  for (int i = 0; i < n; ++i) {
    const double m = 2 * diskMass(rho, p.R[i]) / dt, I = 2 * diskMomentOfInertia(rho, p.R[i]) / dt;
    drag.segment(3 * i, 3) << translationalDrag() + m, translationalDrag() + m,
        rotationalDrag(p.R[i]) + I;
  }
  drag[wall] = s.walls.drag;
  for (int i = 0; i + 1 < static_cast<int>(nl.start.size()); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (pk.fn <= 0) continue;
      const int j = pk.partner;
      // Relative displacement along a unit direction: coefficients over degrees of freedom.
      using Row = std::vector<std::pair<int, double>>;
      auto row = [&](double ex, double ey, bool spin) {
        Row r{{3 * j, ex}, {yDof(j), ey}, {3 * i, -ex}, {yDof(i), -ey}};
        if (spin) r.insert(r.end(), {{3 * j + 2, -p.R[j]}, {3 * i + 2, -p.R[i]}});
        return r;
      };
      auto add = [&](const Row& r, double stiffness) {
        for (const auto& [a, ca] : r)
          for (const auto& [b, cb] : r) K(a, b) += stiffness * ca * cb;
      };
      double kn = law.kn;
      if (zeta > 0 && p.isFree(i) && p.isFree(j)) {
        const double mEff = reducedMass(diskMass(rho, p.R[i]), diskMass(rho, p.R[j]));
        kn += 2 * normalDamping(zeta, law.kn, mEff) / dt;
      }
      add(row(pk.nx, pk.ny, false), kn);
      if (law.friction() && !pk.sliding) add(row(-pk.ny, pk.nx, true), law.kt);
    }
  std::vector<int> keep;
  for (int d = 0; d <= wall; ++d)
    if (movable(d)) keep.push_back(d);
  Eigen::MatrixXd A(keep.size(), keep.size());
  for (size_t a = 0; a < keep.size(); ++a)
    for (size_t b = 0; b < keep.size(); ++b)
      A(a, b) = K(keep[a], keep[b]) / std::sqrt(drag[keep[a]] * drag[keep[b]]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff() * sim.dt();
}

TEST(Guards, StabilityEstimateMatchesADenseEigensolve) {
  for (double mu : {0.0, 0.5}) {
    Simulation sim = sheared(mu);
    const double exact = denseDtLambdaMax(sim), estimate = explicitStability(sim).dtLambda;
    EXPECT_LE(estimate, exact * (1 + 1e-9)) << "a Rayleigh quotient is a lower bound";
    // Within 10%: 30 iterations converge at a rate set by the state's spectral gap (5-6% low
    // on some sheared states); the guard trips at dt lambda_max = 2 and looks again every
    // 4096 steps, and chatter past the edge only grows.
    EXPECT_GT(estimate, 0.90 * exact) << "30 power iterations get within 10%, mu_p " << mu;
  }
}

TEST(Guards, InertialStabilityCountsTheDashpots) {
  // Heavy disks at restitution 0.1 (damping ratio 0.59): the dashpots act with the last
  // velocities, so they stiffen the linearised step by 2 c_n / dt per contact. The estimate
  // follows the dense eigensolve with them, and lies well above the exact value without them
  // (the bound of any estimate that leaves them out, which would pass steps they make chatter).
  Scene sc = testing::quickScene(150, 0.5, 0.02, 1.0);
  sc.preshear_strain = 0;
  sc.integrator = IntegratorKind::Inertial;
  sc.density = 1000;
  sc.restitution = 0.1;
  Simulation sim(sc);
  sim.finishPreparation();
  sim.advance(300);
  const double exact = denseDtLambdaMax(sim), estimate = explicitStability(sim, 100).dtLambda;
  EXPECT_LE(estimate, exact * (1 + 1e-9));
  EXPECT_GT(estimate, 0.90 * exact);
  EXPECT_GT(estimate, 1.3 * denseDtLambdaMax(sim, false)) << "the dashpots' share";
}

TEST(Guards, StabilityGuardSeesAnUnstableTopWall) {
  // wall_drag 1e-3: the top wall's own mode, k_n (contacts) / eta_w, is the stiffest.
  Simulation sim = sheared();
  Scene light = sim.scene();
  light.wall_drag = 1e-3;
  sim.changeParameters(light);
  const StabilityEstimate st = explicitStability(sim);
  EXPECT_GT(st.dtLambda, 2.0);
  EXPECT_GT(st.wallShare, 0.9);
  const auto m = checkStability(sim);
  EXPECT_TRUE(contains(m, "mostly the top wall's height")) << m.value_or("");
  EXPECT_TRUE(contains(m, "raise wall_drag above")) << m.value_or("");
}

// ---- end to end ---------------------------------------------------------------------------

using nlohmann::json;

TEST(Guards, BinaryStopsAFailingRunWithExitCode3AndNamesTheLastCheckpoint) {
  // A run resumed from a good checkpoint at the start of shear, whose dense start at J = 1
  // overloads the contacts within ~100 steps (see HardCases.FluidLikeJ1FromADenseStart...).
  const std::string dir = cli::scratchDir("guard_e2e");
  Scene sc = testing::quickScene(150, 0.5, 1.0, 2.0);
  sc.name = "overload";
  Simulation sim(sc);
  sim.finishPreparation();
  json header = {{"shearlab_log", 1}, {"scene", sc.name}, {"scene_hash", sceneHash(sc)}};
  const int64_t logBytes = ObservableLog::create(dir + "/observables.jsonl", header).bytes();
  CheckpointHeader h{kVersion, sceneHash(sc), sceneToJson(sc).dump(), logBytes, 0.0};
  writeCheckpoint(dir + "/checkpoint.bin", h, sim);

  const cli::Result r = cli::run({"run", "--resume", dir, "--threads", "1"});
  EXPECT_EQ(r.code, 3) << r.err;
  for (const char* part : {"numerical failure: overlap h/D = ", "between disks", "at shear step",
                           "(strain ", "last good checkpoint: "})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << "\n" << r.err;
  EXPECT_NE(r.err.find("last good checkpoint: " + dir + "/checkpoint.bin"), std::string::npos)
      << r.err;
  // The log was flushed sample by sample: valid line by line, the failing sample not in it.
  const LogContents log = readObservableLog(dir + "/observables.jsonl");
  EXPECT_GE(log.samples.size(), 1u);
  for (const Sample& s : log.samples) EXPECT_LE(s.overlap_max, sc.max_overlap);
  EXPECT_FALSE(cli::fs::exists(dir + "/summary.json")) << "no summary of a failed run";
  EXPECT_TRUE(readCheckpoint(dir + "/checkpoint.bin").header.logBytes == logBytes)
      << "the good checkpoint is kept";
}

TEST(Guards, BinaryStopsAnUnstableTimeStepWithExitCode3) {
  const std::string dir = cli::scratchDir("guard_dt");
  const std::string preset = dir + "/chatter.json";
  cli::writeFile(
      preset,
      R"({"N": 150, "mu_p": 0.5, "J": 0.05, "strain": 1, "dt_factor": 0.8, "max_affine_step": 100,
    "preparation": "direct", "initial_phi": 0.78, "seed": 3, "sample_every": 0.01,
    "transient_block": 0.1, "error_block": 0.05, "bulk_margin": 1.5})");
  const cli::Result r = cli::run({"run", preset, "--out", dir + "/out", "--threads", "1"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("the explicit time step is unstable: dt lambda_max = "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("lower dt_factor below"), std::string::npos) << r.err;
  EXPECT_NO_THROW(readObservableLog(dir + "/out/observables.jsonl"));
}

}  // namespace
}  // namespace shearlab
