// The engine's one entry point: owns the state and the modules the scene switches on, steps
// through preparation and shear, measures samples and publishes snapshots. The CLI, the GUI,
// tests and benchmarks all drive this class; none re-implements a step.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/gap_profiles.h"
#include "engine/analysis/rigidity.h"
#include "engine/io/binary_io.h"
#include "engine/physics/boundaries.h"
#include "engine/physics/contacts.h"
#include "engine/physics/implicit_integrator.h"
#include "engine/physics/inertial_integrator.h"
#include "engine/physics/integrators.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/observables.h"
#include "engine/physics/state.h"
#include "engine/physics/stiffest_mode.h"
#include "engine/run/snapshot.h"
#include "engine/scene/scene.h"

namespace shearlab {

// Threads worth using for `grains` grains on a machine offering `available`: a step is too
// short to share below a few thousand grains (the barriers cost more than they save, and on a
// busy machine a descheduled thread stalls the others at every barrier).
int recommendedThreads(size_t grains, int available);

class Simulation {
 public:
  explicit Simulation(const Scene& scene, int threads = 1);
  // Warm start: the grains and walls of another run's state (same N), shearing at this
  // scene's parameters from the start, pre-shear included; contacts start afresh.
  Simulation(const Scene& scene, const State& from, int threads = 1);
  // A simulation saved by save(), for the same scene.
  static std::unique_ptr<Simulation> restore(const Scene& scene, BinaryReader& in, int threads);

  void step();  // one step of the current phase; phase changes happen inside
  Phase phase() const { return phase_; }
  // In the shear or after it (strain and shear steps count from its start).
  bool shearing() const { return phase_ == Phase::Shear || phase_ == Phase::Done; }
  bool done() const { return phase_ == Phase::Done; }

  // True right after a step that closes a sampling interval of the shear.
  bool sampleDue() const;
  const Sample& takeSample();
  const std::vector<Sample>& samples() const { return samples_; }
  // What the interval since the last sample has summed so far.
  const IntervalSums& intervalSums() const { return interval_; }
  // The rigid-cluster size histogram of the last sample that ran the pebble game, once.
  struct RigidSizes {
    int64_t step = 0;
    double strain = 0;
    std::vector<int64_t> lower, counts;
  };
  std::optional<RigidSizes> takeRigidSizes() { return std::exchange(rigidSizes_, std::nullopt); }
  const GapProfileSeries& profiles() const { return profiles_; }  // one per sample

  const Scene& scene() const { return scene_; }
  const State& state() const { return state_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const ContactLaw& contactLaw() const { return law_; }
  const StepRecord& lastStep() const { return last_; }
  // The last implicit step's linear solve (zeros unless the scene is overdamped_implicit).
  const ImplicitSolveStats& lastImplicitSolve() const { return implicit_.lastSolve(); }
  // Contact power of the last step (from the stored contacts and velocities).
  ContactPower lastStepContactPower() const { return storedContactPower(state_, neighbors_, law_); }
  double strain() const { return state_.strain; }
  double dt() const { return shearing() ? scene_.dt() : scene_.preparationDt(); }
  // The integrator's last step: dt, or the last substep of an adaptive one.
  double stepDt() const { return lastDt_ > 0 ? lastDt_ : dt(); }
  int substeps() const { return substeps_; }       // of the last shear step (1 unless adaptive)
  int64_t shearSteps() const { return endStep_; }  // the shear ends after this step
  int64_t prepSteps() const { return prepSteps_; }
  double shearProgress() const;
  // True while the start-up pre-shear runs (its samples are flagged and never steady).
  bool inPreshear() const { return phase_ == Phase::Shear && state_.step < preshearEndStep_; }
  int64_t preshearSteps() const { return preshearEndStep_; }
  // until_steady: end the shear after the current step (a whole sampling interval).
  void stopShear();
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::string status() const;  // one line for progress output

  std::shared_ptr<const Snapshot> snapshot() const;
  int threads() const { return threads_; }
  void setThreads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  // The force pass's kernel: both give the same bits, so only tests and benchmarks force one.
  void setPairPass(PairPass pass) { pairPass_ = pass; }

  void save(BinaryWriter& out) const;

  // Changes parameters of a running simulation (between two steps): the fields the schema
  // marks editable (J, mu_p, Delta, dt_factor, wall_drag, strain, sampling and guard
  // settings, ...). Others define the particles, the box or the start: std::invalid_argument
  // names them.
  void changeParameters(const Scene& next);

  // Fault injection for tests of the guards: direct write access to the state. Nothing else
  // may use it; everything else goes through step() and changeParameters().
  State& stateForFaultInjection() { return state_; }

  // For tests: run n steps of whatever phase is current (samples are taken when due).
  void advance(int64_t steps);
  // Skip ahead: finish preparation now.
  void finishPreparation();

 private:
  struct RestoreTag {};
  Simulation(const Scene& scene, int threads, RestoreTag);
  void load(BinaryReader& in);
  void stepPreparation();
  void stepShear();
  void shearSubstep(double dt, double weight, bool preshear, StepRecord& sum);
  double shearStiffestRate(double dt);  // dt: the whole step (the drags of the inertial mode)
  // adaptive_stability, less what the inertial step's dashpots need (dampedStability).
  double substepStability() const;
  void startShear();
  void setTopWallDrag();
  void setImplicitSolver();  // from the scene: at construction and when it changes
  void estimatePreparationLeft();
  void rebuildNeighbors();
  double maxFreeSpeed() const;
  double rmsFreeSpeed() const;
  double maxOverlap() const;
  bool rigidityDue(double previousStrain) const;
  bool leesEdwards() const { return scene_.boundary == BoundaryKind::LeesEdwards; }
  void makeLeesEdwards();

  Scene scene_;
  int threads_ = 1;
  PairPass pairPass_ = PairPass::Automatic;
  Phase phase_ = Phase::Sediment;
  State state_;
  NeighborList neighbors_;
  ContactLaw law_;
  std::unique_ptr<Boundary> walls_;  // RoughWalls, or LeesEdwards (the sheared images)
  OverdampedExplicit integrator_;    // preparation, and the shear unless the scene is inertial
  InertialExplicit inertial_;
  OverdampedImplicit implicit_;  // the shear of an overdamped_implicit scene
  Sedimentation sedimentation_;
  bool previousValid_ = false;  // stored velocities belong to the previous step
  bool countLagged_ = false;    // the previous step's contact power belongs to the shear
  double maxDisp2_ = 0;
  double lastDt_ = 0;       // dt of the integrator's last step (a substep if adaptive)
  double lastWeight_ = 1;   // its share of the scene's dt, for its lagged contact power
  double lastSpeed_ = 0;    // its fastest contact point, for the next substep's bound; < 0: unknown
  int substeps_ = 0;        // in the last shear step (not checkpointed: progress only)
  StiffestMode shearMode_;  // the adaptive explicit step's warm start
  ModeWeights shearWeights_;  // its drag weights, refilled each step in the same memory
  StepRecord last_;
  int64_t prepSteps_ = 0;   // all preparation steps
  int64_t phaseSteps_ = 0;  // steps in the current preparation phase
  double settleSpeed_ = 0;
  double prepWatched_ = 0;         // progress only (not checkpointed): the last check's value
  double prepStepsLeft_ = -1;      // its estimate of the preparation steps left; < 0: none
  ContactPower contactsLagged_;    // sum of lagged contact powers over the shear
  ContactPower contactsAtSample_;  // exact contact-power total at the last sample
  IntervalSums interval_;
  int64_t lastSampleStep_ = 0;
  int64_t stepsPerSample_ = 1;
  int64_t endStep_ = 0;
  int64_t preshearEndStep_ = 0;  // the pre-shear covers the shear steps before this one
  bool holdGap_ = false;         // relaxation of a direct start: the gap stays as placed
  std::vector<Sample> samples_;
  std::optional<RigidSizes> rigidSizes_;  // not checkpointed: written to the log at once
  GapProfileSeries profiles_;
  std::vector<std::string> warnings_;
};

}  // namespace shearlab
