#include "engine/physics/simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/physics/adaptive_step.h"
#include "engine/physics/inertia.h"
#include "engine/physics/lees_edwards.h"
#include "engine/physics/lees_edwards_images.h"
#include "engine/physics/prepare.h"
#include "engine/physics/rng.h"
#include "engine/scene/scene_schema.h"

namespace shearlab {
namespace {
constexpr int64_t kPrepCheckEvery = 100;
// Power iterations of the adaptive explicit step's stiffest mode: per step of the scene's dt
// from the last step's mode, and from a random start.
constexpr int kWarmModeIterations = 3;
constexpr int kColdModeIterations = 30;
// The adaptive step's first substep of the shear, as a share of dt: the preparation's speeds
// say nothing of the shear's, so it measures them.
constexpr double kFirstSubstepShare = 1e-3;
}  // namespace

int recommendedThreads(size_t grains, int available) {
  const int useful = static_cast<int>(grains / 3000);
  return std::max(1, std::min(available, useful));
}

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::Sediment:
      return "sediment";
    case Phase::Relax:
      return "relax";
    case Phase::Shear:
      return "shear";
    case Phase::Done:
      return "done";
  }
  return "?";
}

Simulation::Simulation(const Scene& scene, int threads, RestoreTag)
    : scene_(scene), threads_(std::max(1, threads)) {
  setImplicitSolver();
}

void Simulation::setImplicitSolver() {
  implicit_.setSolver({scene_.implicit_solver == ImplicitSolver::Cholesky
                           ? ImplicitSolverKind::Cholesky
                           : ImplicitSolverKind::ConjugateGradient,
                       scene_.implicit_tolerance, static_cast<int>(scene_.implicit_rounds)});
}

Simulation::Simulation(const Scene& scene, int threads) : Simulation(scene, threads, RestoreTag{}) {
  checkBuildable(scene_);
  Rng rng(scene_.seed);
  if (scene_.preparation == Preparation::Sediment) {
    law_ = ContactLaw{scene_.kn(), scene_.kt(), scene_.mu_p};  // a pile of the scene's grains
    placeForSedimentation(state_, scene_, rng);
    sedimentation_ = Sedimentation{sedimentationGravity(scene_, state_), scene_.kn()};
    // Speed of an isolated mean disk falling: the scale for "at rest".
    settleSpeed_ = sedimentation_.gravity * M_PI * 0.25 / translationalDrag();
    phase_ = Phase::Sediment;
  } else {
    law_ = ContactLaw{scene_.kn(), scene_.kt(), 0.0};  // overlaps relax fastest without friction
    if (leesEdwards()) {
      placeLeesEdwards(state_, scene_, rng);
      makeLeesEdwards();
    } else {
      placeDirect(state_, scene_, rng);
      finishWalls(state_, scene_);
      walls_ = std::make_unique<RoughWalls>(kPressure);
    }
    holdGap_ = true;  // the pre-shear adjusts the gap; here only the overlaps relax
    phase_ = Phase::Relax;
  }
  rebuildNeighbors();
}

Simulation::Simulation(const Scene& scene, const State& from, int threads)
    : Simulation(scene, threads, RestoreTag{}) {
  if (from.nFree != scene_.N) {
    std::ostringstream m;
    m << "cannot warm-start: the run holds " << from.nFree << " free disks but the scene asks "
      << "for N = " << scene_.N << "; set N to " << from.nFree;
    throw std::invalid_argument(m.str());
  }
  if (leesEdwards())
    throw std::invalid_argument("cannot warm-start a Lees-Edwards box (boundary \"lees_edwards\")");
  state_.p = from.p;
  state_.Lx = from.Lx;
  state_.nFree = from.nFree;
  state_.walls = from.walls;
  finishWalls(state_, scene_);  // recentres the wall heights, everything at rest
  walls_ = std::make_unique<RoughWalls>(kPressure);
  law_ = ContactLaw{scene_.kn(), scene_.kt(), scene_.mu_p};
  rebuildNeighbors();
  startShear();
}

void Simulation::makeLeesEdwards() {
  neighbors_.periodicY = true;
  walls_ = std::make_unique<LeesEdwards>(kPressure, &neighbors_, &law_);
}

void Simulation::rebuildNeighbors() {
  neighbors_.rebuild(state_, scene_.skin, law_.friction());
  if (walls_) walls_->reindex(state_);
  maxDisp2_ = 0;
}

double Simulation::maxFreeSpeed() const {
  double v2 = 0;
  const Particles& p = state_.p;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.isFree(i)) v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return std::sqrt(v2);
}

double Simulation::rmsFreeSpeed() const {
  double v2 = 0;
  size_t n = 0;
  const Particles& p = state_.p;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.isFree(i)) v2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i], ++n;
  return n ? std::sqrt(v2 / n) : 0.0;
}

double Simulation::maxOverlap() const {
  double fn = 0;
  for (const PairState& pk : neighbors_.pairs) fn = std::max(fn, pk.fn);
  return fn / law_.kn;
}

void Simulation::step() {
  if (phase_ == Phase::Done) return;
  if (phase_ == Phase::Shear)
    stepShear();
  else
    stepPreparation();
}

void Simulation::stepPreparation() {
  if (neighbors_.stale(maxDisp2_, 0.0, state_.time)) rebuildNeighbors();
  StepInputs in;
  in.dt = scene_.preparationDt();
  in.law = law_;
  in.sedimentation = phase_ == Phase::Sediment ? &sedimentation_ : nullptr;
  in.maxDisplacement = scene_.prep_max_displacement;
  in.holdTopWall = holdGap_;
  in.previousValid = previousValid_;
  in.threads = threads_;
  in.pairPass = pairPass_;
  last_ = integrator_.step(state_, neighbors_, walls_.get(), in);
  previousValid_ = true;
  lastDt_ = in.dt;
  maxDisp2_ = last_.maxDisp2;
  ++prepSteps_;
  if (++phaseSteps_ % kPrepCheckEvery != 0) return;
  estimatePreparationLeft();

  // Budget: generous multiples of the time to fall / relax across the box.
  const int64_t budget = 200000 + 50 * static_cast<int64_t>(state_.p.size());
  if (phase_ == Phase::Sediment) {
    const bool settled = phaseSteps_ >= 1000 && rmsFreeSpeed() < 0.01 * settleSpeed_;
    if (!settled && phaseSteps_ < budget) return;
    if (!settled) {
      std::ostringstream m;
      m << "sedimentation stopped after " << phaseSteps_ << " steps before coming to rest (rms "
        << "speed " << rmsFreeSpeed() / settleSpeed_ << " of the free-fall speed)";
      warnings_.push_back(m.str());
    }
    buildWallsFromSediment(state_, scene_);
    finishWalls(state_, scene_);
    walls_ = std::make_unique<RoughWalls>(kPressure);
    neighbors_ = NeighborList{};  // the particle set changed: contacts start afresh
    previousValid_ = false;
    rebuildNeighbors();
    phase_ = Phase::Relax;  // gravity off: the pile unloads against the top wall's pressure
    phaseSteps_ = 0;
    prepWatched_ = 0;
  } else {
    // Relaxed once the overlaps are those of the imposed pressure, or once everything has come
    // to rest (friction can lock some larger overlaps in): speeds below 3% of p D/(eta0 c_d),
    // the speed at which the pressure's force on one disk would drag it.
    const double restSpeed = 0.03 * kPressure / translationalDrag();
    const bool atRest = phaseSteps_ >= 1000 && rmsFreeSpeed() < restSpeed &&
                        std::abs(state_.walls.topVy) < restSpeed;
    const bool relaxed = maxOverlap() <= 20 * scene_.Delta || atRest;
    if (!relaxed && phaseSteps_ < budget) return;
    if (!relaxed) {
      std::ostringstream m;
      m << "overlap relaxation stopped after " << phaseSteps_ << " steps with max overlap "
        << maxOverlap();
      warnings_.push_back(m.str());
    }
    startShear();
  }
}

// The quantity the current phase waits on (rms speed while sedimenting, the largest overlap
// while relaxing) against its target, and from its decay over the last check an estimate of
// the steps left, for the progress line (exponential decay assumed; none while it grows).
void Simulation::estimatePreparationLeft() {
  const bool sedimenting = phase_ == Phase::Sediment;
  const double now = sedimenting ? rmsFreeSpeed() : maxOverlap();
  const double target = sedimenting ? 0.01 * settleSpeed_ : 20 * scene_.Delta;
  prepStepsLeft_ = -1;
  if (prepWatched_ > now && now > target && target > 0)
    prepStepsLeft_ = kPrepCheckEvery * std::log(now / target) / std::log(prepWatched_ / now);
  prepWatched_ = now;
}

void Simulation::finishPreparation() {
  while (phase_ == Phase::Sediment || phase_ == Phase::Relax) step();
}

void Simulation::startShear() {
  // The contacts of the prepared packing carry over (tangential springs only if friction was
  // already on); its last velocities advance them once more, but their power belongs to the
  // preparation, so the first shear step does not count it.
  state_.time = 0;
  state_.step = 0;
  state_.strain = 0;
  stepsPerSample_ = scene_.stepsPerSample();
  endStep_ = scene_.shearSteps();
  law_ = ContactLaw{scene_.kn(), scene_.kt(), scene_.mu_p};
  rebuildNeighbors();
  countLagged_ = false;
  lastSpeed_ = -1;  // unknown: the preparation's speeds say nothing of the shear's
  contactsLagged_ = contactsAtSample_ = ContactPower{};
  interval_ = IntervalSums{};
  lastSampleStep_ = 0;
  holdGap_ = false;
  // Whole sampling intervals, so that no sample mixes pre-shear and model dynamics; at most
  // half of the run, so that a short run still measures the model.
  const double preshear = std::min(scene_.preshear_strain, 0.5 * scene_.strain);
  const int64_t preshearSamples = std::llround(preshear / scene_.sample_every);
  preshearEndStep_ = std::min(endStep_, preshearSamples * stepsPerSample_);
  phase_ = Phase::Shear;
  setTopWallDrag();
}

void Simulation::setTopWallDrag() {
  // Pre-shear: eta_w = L_x p / (H gamma_dot preshear_rate), so that ln H relaxes at a rate per
  // unit strain independent of J and N (the packing follows affinely, so only the wall's drag
  // resists) and pressure noise moves H by ~0.5% at the default. Never lighter than
  // 0.5 c_d L_x / H: the affine mode's stability needs eta_w >~ 0.1 z c_d L_x / (2 H).
  // At small J the model's own wall is the lighter one (a rate per strain is slow in time):
  // the pre-shear wall is never heavier than it.
  if (leesEdwards()) {  // one barostat throughout, pre-shear or not
    state_.walls.drag = leesEdwardsBoxDrag(scene_, state_);
    return;
  }
  // The walls' own index, not a count over every particle: this runs every pre-shear step.
  const size_t topGrains = static_cast<const RoughWalls&>(*walls_).topGrains();
  const double H = state_.walls.gap(), Lx = state_.Lx;
  const double modelDrag = RoughWalls::topWallDrag(scene_.wall_drag, topGrains);
  // The rate anneals linearly to a tenth over the pre-shear: the wall follows the pressure's
  // noise less and less, so H ends near its mean rather than at one noisy excursion (at
  // J = 0.05 and 400 disks the full rate leaves H +-2% off).
  const double done = static_cast<double>(state_.step) / std::max<int64_t>(1, preshearEndStep_);
  const double rate = scene_.preshear_rate * (1.0 - 0.9 * std::min(1.0, done));
  if (inPreshear())
    state_.walls.drag =
        std::min(modelDrag, std::max(kPressure * Lx / (H * scene_.gammaDot() * rate),
                                     0.5 * kViscosity * kDragCoefficient * Lx / H));
  else
    state_.walls.drag = modelDrag;
}

void Simulation::stopShear() {
  if (phase_ == Phase::Shear) endStep_ = state_.step, phase_ = Phase::Done;
}

void Simulation::stepShear() {
  // One step of the scene's dt: a single integrator step, or (adaptive_dt) equal substeps
  // re-chosen before each, whose records enter this step's weighted by their share of dt.
  const double dt = scene_.dt();
  const int64_t step = state_.step;
  const bool preshear = inPreshear();  // fixed over the step: substeps keep state_.step
  const bool stabilityBound = scene_.adaptive_dt && !scene_.implicit();
  const double stability = substepStability();
  double stiffness = 0;
  StepRecord sum;
  substeps_ = 0;
  for (double remaining = dt; remaining > 0;) {
    SubstepBounds bounds;
    if (scene_.adaptive_dt) {
      // Once per step, and again while no contact is in touch (a warm start's first substep).
      if (stabilityBound && !(stiffness > 0)) stiffness = shearStiffestRate(dt);
      if (stiffness > 0) bounds.stability = stability / stiffness;
      if (lastSpeed_ < 0)  // no speed known yet: a short first substep measures it
        bounds.displacement = kFirstSubstepShare * dt;
      else if (lastSpeed_ > 0)
        bounds.displacement = scene_.adaptive_displacement * scene_.Delta / lastSpeed_;
    }
    const double sub = nextSubstep(remaining, bounds, kMaxSubstepsPerStep - substeps_);
    remaining = sub < remaining ? remaining - sub : 0.0;
    shearSubstep(sub, sub / dt, preshear, sum);
    state_.step = remaining > 0 ? step : step + 1;
    ++substeps_;
  }
  last_ = sum;
  interval_.add(last_, dt);
  if (preshear && !inPreshear()) setTopWallDrag();  // the model's own wall from here on
  if (state_.step >= endStep_) phase_ = Phase::Done;
}

void Simulation::shearSubstep(double dt, double weight, bool preshear, StepRecord& sum) {
  const double gd = scene_.gammaDot();
  if (neighbors_.stale(maxDisp2_, gd, state_.time)) rebuildNeighbors();
  StepInputs in;
  in.dt = dt;
  in.previousDt = lastDt_;
  in.gammaDot = gd;
  in.law = law_;
  in.previousValid = previousValid_;
  in.threads = threads_;
  in.pairPass = pairPass_;
  // The Lees-Edwards barostat is always on. An implicit scene's pre-shear keeps its wall with
  // the disks in the solve instead: the affine barostat is an explicit update of the whole
  // packing, unstable at large steps (dt_factor 30 overlapped 0.15 D at J = 1e-4).
  in.affineDilation = (preshear && !scene_.implicit()) || leesEdwards();
  in.pressure = kPressure;
  if (preshear || leesEdwards()) setTopWallDrag();  // follows H
  StepRecord r;
  if (scene_.inertial()) {
    // Only the shear's first substep starts from the affine flow: the later ones go on from it.
    const bool first = state_.step == 0 && substeps_ == 0;
    inertial_.setMaterial({scene_.density, scene_.restitution, 1.0, first});
    r = inertial_.step(state_, neighbors_, walls_.get(), in);
  } else if (scene_.implicit()) {
    r = implicit_.step(state_, neighbors_, walls_.get(), in);
  } else {
    r = integrator_.step(state_, neighbors_, walls_.get(), in);
  }
  previousValid_ = true;
  lastDt_ = dt;
  lastSpeed_ = r.maxSpeed;
  r.maxMove = r.maxSpeed * dt;
  maxDisp2_ = r.maxDisp2;
  // The lagged contact power belongs to the substep before, weighted by its share.
  const ContactPower lagged = r.previousContacts * lastWeight_;
  if (countLagged_) contactsLagged_ += lagged;
  countLagged_ = true;
  lastWeight_ = weight;
  state_.strain += gd * dt;
  if (weight == 1.0) {  // a whole step: its record as it is
    sum = r;
    sum.previousContacts = lagged;
    return;
  }
  sum.previousContacts += lagged;
  sum.walls.topX += weight * r.walls.topX, sum.walls.topY += weight * r.walls.topY;
  sum.walls.bottomX += weight * r.walls.bottomX, sum.walls.bottomY += weight * r.walls.bottomY;
  sum.P_ext += weight * r.P_ext;
  sum.D_visc += weight * r.D_visc;
  sum.D_int += weight * r.D_int;
  sum.D_coll += weight * r.D_coll;
  sum.kineticChange += r.kineticChange;  // an energy, not a rate: the step's is their sum
  sum.gap += weight * r.gap;
  sum.maxDisp2 = r.maxDisp2;
  sum.maxSpeed = std::max(sum.maxSpeed, r.maxSpeed);
  sum.maxMove = std::max(sum.maxMove, r.maxMove);
}

// lambda_max of the explicit shear step over the contacts in touch, refined by a few
// iterations from the last step's mode (a cold start takes more); the top wall's height moves
// with the disks once the pre-shear (whose affine barostat keeps it soft) is over. With
// inertia the drags gain 2 m / dt at the whole step dt: lambda_max only falls as the substep
// shortens, so a substep within adaptive_stability / lambda_max at dt is within it at its own
// length too (by up to dt over the substep too short where the mass dominates).
double Simulation::shearStiffestRate(double dt) {
  const double wallDrag = inPreshear() ? 0.0 : state_.walls.drag;
  const double rho = scene_.inertial() ? scene_.density : 0.0;
  fillDragWeights(state_, law_.friction(), wallDrag, rho, dt, shearWeights_);
  iterateStiffestMode(state_, neighbors_, law_, shearWeights_, kWarmModeIterations,
                      kColdModeIterations, shearMode_);
  return std::max(shearMode_.lambda, shearMode_.diagonal);
}

double Simulation::substepStability() const {
  if (!scene_.inertial() || !(scene_.restitution < 1)) return scene_.adaptive_stability;
  return dampedStability(scene_.adaptive_stability, dampingRatio(scene_.restitution));
}

bool Simulation::sampleDue() const {
  if (phase_ != Phase::Shear && phase_ != Phase::Done) return false;
  return interval_.steps > 0 && state_.step - lastSampleStep_ >= stepsPerSample_;
}

const Sample& Simulation::takeSample() {
  ContactPower exact = contactsLagged_;
  exact += lastStepContactPower() * lastWeight_;
  // Positions go back by the last (sub)step to where the velocities belong.
  SampleInputs in{&state_,           &neighbors_, law_.kn,           law_.friction(),
                  scene_.gammaDot(), lastDt_,     scene_.bulk_margin};
  in.preshear = state_.step <= preshearEndStep_ && preshearEndStep_ > 0;
  in.periodicY = leesEdwards();
  if (scene_.inertial()) in.density = scene_.density;
  in.implicitStep = scene_.implicit();
  const double previousStrain = samples_.empty() ? 0.0 : samples_.back().strain;
  samples_.push_back(measureSample(in, interval_, exact - contactsAtSample_));
  if (rigidityDue(previousStrain)) {
    const RigidityResult r = analyseRigidity(rigidityInput(state_, neighbors_, law_.friction()));
    Sample& s = samples_.back();
    s.rigid_clusters = static_cast<double>(r.clustersWithAtLeast(3));
    s.rigid_largest_share = r.largestShare();
    s.rigid_spanning = r.spanning() ? 1.0 : 0.0;
    const Particles& p = state_.p;
    s.rigid_rotation =
        rigidRotation(r, {p.x, p.y, p.vx, p.vy, p.kind, state_.Lx}, scene_.gammaDot());
    RigidSizes sizes;
    sizes.counts = clusterSizeHistogram(r, sizes.lower);
    sizes.step = state_.step;
    sizes.strain = state_.strain;
    rigidSizes_ = std::move(sizes);
  }
  profiles_.append(state_.strain, measureGapProfile(in, law_.kt));
  contactsAtSample_ = exact;
  interval_ = IntervalSums{};
  lastSampleStep_ = state_.step;
  return samples_.back();
}

// Due at the sample nearest each multiple of rigidity_every: sample strains are whole steps, so
// a multiple may fall a little short of its sample; a quarter interval of slack takes that one.
// Stateless, so a resumed run analyses the same samples.
bool Simulation::rigidityDue(double previousStrain) const {
  const double every = scene_.rigidity_every;
  if (!(every > 0)) return false;
  const double slack = 0.25 * scene_.sample_every;
  return std::floor((state_.strain + slack) / every) > std::floor((previousStrain + slack) / every);
}

void Simulation::advance(int64_t steps) {
  for (int64_t k = 0; k < steps && !done(); ++k) {
    step();
    if (sampleDue()) takeSample();
  }
}

double Simulation::shearProgress() const {
  if (phase_ == Phase::Done) return 1.0;
  if (phase_ != Phase::Shear) return 0.0;
  return static_cast<double>(state_.step) / static_cast<double>(std::max<int64_t>(1, endStep_));
}

std::string Simulation::status() const {
  std::ostringstream m;
  m.precision(3);
  if (phase_ == Phase::Sediment)
    m << "sedimenting: step " << phaseSteps_ << ", rms speed " << rmsFreeSpeed() / settleSpeed_
      << " of free fall (rest below 0.01)";
  else if (phase_ == Phase::Relax)
    m << "relaxing overlaps: step " << phaseSteps_ << ", max overlap " << maxOverlap()
      << " (done at " << 20 * scene_.Delta << ")";
  else
    m << "strain " << strain() << " / " << scene_.strain;
  if (shearing() && scene_.adaptive_dt) m << ", " << substeps_ << " substeps per step";
  if (shearing() && scene_.implicit() && implicit_.lastSolve().iterations > 0)
    m << ", " << implicit_.lastSolve().iterations << " CG iterations per step";
  if ((phase_ == Phase::Sediment || phase_ == Phase::Relax) && prepStepsLeft_ >= 0)
    m << ", ~" << std::llround(prepStepsLeft_) << " steps left";
  return m.str();
}

std::shared_ptr<const Snapshot> Simulation::snapshot() const {
  auto snap = std::make_shared<Snapshot>();
  const Particles& p = state_.p;
  const size_t n = p.size();
  snap->scene = scene_.name;
  snap->phase = phase_;
  snap->step = state_.step;
  snap->time = state_.time;
  snap->strain = strain();
  snap->gammaDot = phase_ == Phase::Shear || phase_ == Phase::Done ? scene_.gammaDot() : 0.0;
  snap->mu_p = law_.mu;
  snap->Lx = state_.Lx;
  snap->yBottom = state_.walls.yBottom;
  snap->yTop = state_.walls.yTop;
  snap->topShift = state_.walls.topShift;
  snap->bulkLo = state_.walls.yBottom + state_.walls.surfaceBottom + scene_.bulk_margin;
  snap->bulkHi = state_.walls.yTop + state_.walls.surfaceTop - scene_.bulk_margin;
  for (auto* a : {&snap->x, &snap->y, &snap->R, &snap->vx, &snap->vy, &snap->w, &snap->theta})
    a->resize(n);
  snap->kind.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(p.id[i]);
    snap->x[k] = p.x[i] - state_.Lx * std::floor(p.x[i] / state_.Lx);
    snap->y[k] = p.y[i];
    snap->R[k] = p.R[i];
    snap->vx[k] = p.vx[i];
    snap->vy[k] = p.vy[i];
    snap->w[k] = p.w[i];
    snap->theta[k] = p.theta[i];
    snap->kind[k] = p.kind[i];
  }
  const NeighborList& nl = neighbors_;
  const bool friction = !nl.xi.empty();
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (pk.fn <= 0) continue;
      snap->contacts.push_back({p.id[i], p.id[pk.partner], pk.fn,
                                friction ? -law_.kt * nl.xi[k] : 0.0, pk.nx, pk.ny,
                                friction ? pk.sliding != 0 : true});
    }
  if (leesEdwards()) wrapSnapshotLeesEdwards(*snap);
  if (!samples_.empty()) snap->latest = samples_.back();
  snap->checksum = snapshotChecksum(*snap);
  return snap;
}

void Simulation::changeParameters(const Scene& next) {
  // The schema says which fields may change while running; the others define the particles,
  // the box or the start.
  std::vector<std::string> fixed;
  for (const FieldSpec& f : sceneFields())
    if (!f.editable && f.valueText(next) != f.valueText(scene_)) fixed.push_back(f.name);
  if (!fixed.empty()) {
    std::string m = "cannot change a running simulation's";
    for (const auto& f : fixed) m += " " + f;
    throw std::invalid_argument(m + ": start a new run instead");
  }
  // The run still ends on a sample: whole sampling intervals from the last sample taken.
  const double sampled = samples_.empty() ? 0.0 : samples_.back().strain;
  const double remaining = next.strain - sampled;
  scene_ = next;
  setImplicitSolver();
  if (shearing()) lastSpeed_ = -1;  // the edit may change the flow: the next substep measures it
  if (walls_) setTopWallDrag();
  if (phase_ == Phase::Shear || phase_ == Phase::Done) {
    law_ = ContactLaw{scene_.kn(), scene_.kt(), scene_.mu_p};
    stepsPerSample_ = scene_.stepsPerSample();
    const int64_t samples = std::max<int64_t>(0, std::llround(remaining / scene_.sample_every));
    endStep_ = std::max(state_.step, lastSampleStep_ + samples * stepsPerSample_);
    phase_ = state_.step >= endStep_ ? Phase::Done : Phase::Shear;
  } else if (law_.friction()) {
    law_ = ContactLaw{scene_.kn(), scene_.kt(), scene_.mu_p};
  }
  // The rebuild criterion assumed the old shear rate; the friction switch needs the state.
  rebuildNeighbors();
}

// ---- checkpoint state ---------------------------------------------------------------------

namespace {
// 2: Sample gained gamma_dot, Omega, D~, preshear; 3: rigid_*; 4: rigid_rotation; 5: the
// inertial mode's Sample, StepRecord and IntervalSums fields
// 6: the adaptive step's last substep (dt, weight, speed) and StepRecord::maxSpeed;
// 7: StepRecord::maxMove; 8: IntervalSums::kineticRate (was the energy change, over the
// scene's current dt at the sample)
constexpr uint32_t kStateFormat = 8;
// Read and converted: the layout is the same, only the kinetic sum's meaning changed.
constexpr uint32_t kConvertedStateFormat = 7;

void putParticles(BinaryWriter& o, const Particles& p) {
  for (auto* a : {&p.x, &p.y, &p.R, &p.vx, &p.vy, &p.w, &p.theta, &p.fx, &p.fy, &p.tq}) o.put(*a);
  o.put(p.kind);
  o.put(p.id);
}
void getParticles(BinaryReader& in, Particles& p) {
  for (auto* a : {&p.x, &p.y, &p.R, &p.vx, &p.vy, &p.w, &p.theta, &p.fx, &p.fy, &p.tq}) in.get(*a);
  in.get(p.kind);
  in.get(p.id);
  const size_t n = p.x.size();
  for (auto* a : {&p.y, &p.R, &p.vx, &p.vy, &p.w, &p.theta, &p.fx, &p.fy, &p.tq})
    if (a->size() != n) throw CheckpointError("checkpoint particle arrays disagree in length");
  if (p.kind.size() != n || p.id.size() != n)
    throw CheckpointError("checkpoint particle arrays disagree in length");
}
}  // namespace

void Simulation::save(BinaryWriter& o) const {
  o.put(kStateFormat);
  o.put(static_cast<uint8_t>(phase_));
  putParticles(o, state_.p);
  o.put(state_.Lx);
  o.put(state_.time);
  o.put(state_.step);
  o.put(state_.strain);
  o.put(state_.walls);
  o.put(state_.nFree);
  const NeighborList& nl = neighbors_;
  o.put(nl.start);
  o.put(nl.split);
  o.put(nl.pairs);
  o.put(nl.xi);
  o.put(nl.rowStart);
  o.put(nl.x0);
  o.put(nl.y0);
  o.put(nl.time0);
  o.put(nl.maxContactDistance);
  o.put(nl.skin);
  o.put(nl.builds);
  o.put(law_);
  o.put(static_cast<uint8_t>(walls_ != nullptr));
  o.put(sedimentation_);
  o.put(static_cast<uint8_t>(previousValid_));
  o.put(static_cast<uint8_t>(countLagged_));
  o.put(maxDisp2_);
  o.put(last_);
  o.put(prepSteps_);
  o.put(phaseSteps_);
  o.put(settleSpeed_);
  o.put(contactsLagged_);
  o.put(contactsAtSample_);
  o.put(interval_);
  o.put(lastSampleStep_);
  o.put(stepsPerSample_);
  o.put(endStep_);
  o.put(preshearEndStep_);
  o.put(static_cast<uint8_t>(holdGap_));
  o.put(lastDt_);
  o.put(lastWeight_);
  o.put(lastSpeed_);
  o.put(shearMode_.vector);
  o.put(static_cast<uint8_t>(shearMode_.friction));
  o.put(samples_);
  o.put<uint64_t>(warnings_.size());
  for (const auto& w : warnings_) o.put(w);
  profiles_.save(o);
}

void Simulation::load(BinaryReader& in) {
  const uint32_t format = in.read<uint32_t>();
  if (format != kStateFormat && format != kConvertedStateFormat)
    throw CheckpointError("checkpoint state format " + std::to_string(format) +
                          (format < kStateFormat ? " (an older shearlab)" : " (a newer shearlab)") +
                          ": this shearlab reads format " + std::to_string(kStateFormat) +
                          " (and " + std::to_string(kConvertedStateFormat) +
                          "); continue that run with the shearlab that wrote it, or start it "
                          "again");
  const uint8_t phase = in.read<uint8_t>();
  if (phase > static_cast<uint8_t>(Phase::Done)) throw CheckpointError("corrupt checkpoint phase");
  phase_ = static_cast<Phase>(phase);
  getParticles(in, state_.p);
  in.get(state_.Lx);
  in.get(state_.time);
  in.get(state_.step);
  in.get(state_.strain);
  in.get(state_.walls);
  in.get(state_.nFree);
  NeighborList& nl = neighbors_;
  in.get(nl.start);
  in.get(nl.split);
  in.get(nl.pairs);
  in.get(nl.xi);
  in.get(nl.rowStart);
  in.get(nl.x0);
  in.get(nl.y0);
  in.get(nl.time0);
  in.get(nl.maxContactDistance);
  in.get(nl.skin);
  in.get(nl.builds);
  nl.near.clear();  // listed for the pairs this object held before
  in.get(law_);
  const bool hasWalls = in.read<uint8_t>() != 0;
  in.get(sedimentation_);
  previousValid_ = in.read<uint8_t>() != 0;
  countLagged_ = in.read<uint8_t>() != 0;
  in.get(maxDisp2_);
  in.get(last_);
  in.get(prepSteps_);
  in.get(phaseSteps_);
  in.get(settleSpeed_);
  in.get(contactsLagged_);
  in.get(contactsAtSample_);
  in.get(interval_);
  // Format 7 summed the interval's kinetic energy changes and its sample divided them by the
  // scene's dt then: over the same dt now, the sample comes out the same.
  if (format == kConvertedStateFormat) interval_.kineticRate /= scene_.dt();
  in.get(lastSampleStep_);
  in.get(stepsPerSample_);
  in.get(endStep_);
  in.get(preshearEndStep_);
  holdGap_ = in.read<uint8_t>() != 0;
  in.get(lastDt_);
  in.get(lastWeight_);
  in.get(lastSpeed_);
  in.get(shearMode_.vector);
  shearMode_.friction = in.read<uint8_t>() != 0;
  in.get(samples_);
  const uint64_t nw = in.read<uint64_t>();
  if (nw > 1000) throw CheckpointError("corrupt checkpoint warnings");
  warnings_.resize(nw);
  for (auto& w : warnings_) in.get(w);
  if (!in.atEnd()) profiles_.load(in);  // state written before the profiles has none
  if (!in.atEnd()) throw CheckpointError("checkpoint has trailing data");

  // Cross-checks: indices must stay inside the arrays they address.
  const size_t n = state_.p.size(), pairs = nl.pairs.size();
  bool ok = nl.start.size() == n + 1 && nl.split.size() == n && nl.x0.size() == n &&
            nl.y0.size() == n && !nl.rowStart.empty() && (nl.xi.empty() || nl.xi.size() == pairs) &&
            law_.friction() == !nl.xi.empty();
  for (size_t i = 0; ok && i < n; ++i)
    ok = nl.start[i] <= nl.split[i] && nl.split[i] <= nl.start[i + 1];
  ok = ok && nl.start.front() == 0 && static_cast<size_t>(nl.start.back()) == pairs;
  for (size_t k = 0; ok && k < pairs; ++k)
    ok = nl.pairs[k].partner >= 0 && static_cast<size_t>(nl.pairs[k].partner) < n &&
         nl.pairs[k].image >= -1 && nl.pairs[k].image <= 1 && nl.pairs[k].imageY >= -1 &&
         nl.pairs[k].imageY <= 1;
  for (size_t r = 0; ok && r + 1 < nl.rowStart.size(); ++r)
    ok = nl.rowStart[r] <= nl.rowStart[r + 1];
  ok = ok && nl.rowStart.front() == 0 && static_cast<size_t>(nl.rowStart.back()) == n;
  for (size_t i = 0; ok && i < n; ++i)
    ok = state_.p.kind[i] <= 2 && state_.p.id[i] >= 0 && static_cast<size_t>(state_.p.id[i]) < n;
  // Geometry the neighbour search can rely on (only a crafted file could break it).
  for (size_t i = 0; ok && i < n; ++i)
    ok = std::isfinite(state_.p.x[i]) && std::isfinite(state_.p.y[i]) && state_.p.R[i] > 0 &&
         std::isfinite(state_.p.R[i]);
  ok = ok && std::isfinite(state_.Lx) && state_.Lx > 0;
  if (!ok) throw CheckpointError("checkpoint state is inconsistent");
  nl.setOwners();  // not stored: follows from start
  if (hasWalls && leesEdwards()) {
    makeLeesEdwards();
    walls_->reindex(state_);
  } else if (hasWalls) {
    walls_ = std::make_unique<RoughWalls>(kPressure);
    walls_->reindex(state_);
  }
}

std::unique_ptr<Simulation> Simulation::restore(const Scene& scene, BinaryReader& in, int threads) {
  std::unique_ptr<Simulation> sim(new Simulation(scene, threads, RestoreTag{}));
  sim->load(in);
  return sim;
}

}  // namespace shearlab
