#include "run.h"

#include <omp.h>
#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/checkpoint.h"
#include "engine/io/preset.h"
#include "engine/io/profiles_json.h"
#include "engine/io/xyz.h"
#include "engine/physics/prepare.h"
#include "engine/run/guards.h"
#include "engine/run/wall_clock.h"
#include "engine/scene/scene_schema.h"
#include "engine/version.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What this process may allocate: the least of the memory available on the machine, the
// cgroup's limit (containers, batch systems) and the address-space limit (ulimit -v).
double availableMemoryBytes() {
  double available = 0;
  {
    std::ifstream f("/proc/meminfo");
    std::string key;
    double kb = 0;
    while (f >> key >> kb) {
      if (key == "MemAvailable:") available = kb * 1024;
      f.ignore(256, '\n');
    }
  }
  auto lower = [&](double limit) {
    if (limit > 0 && (available <= 0 || limit < available)) available = limit;
  };
  for (const char* file :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream f(file);
    double limit = 0;
    if (f >> limit) lower(limit);  // "max" (no limit) does not parse
  }
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    lower(static_cast<double>(rl.rlim_cur));
  return available;
}

}  // namespace

void prepareOutputFolder(const std::string& dir, bool resuming, bool force) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunInputError("cannot create output folder '" + dir + "': " + ec.message());
  if (!fs::is_directory(dir)) throw RunInputError("output path '" + dir + "' is not a folder");
  const std::string probe = dir + "/.shearlab-write-test";
  {
    std::ofstream f(probe);
    f << "test\n";
    f.flush();
    if (!f) {
      fs::remove(probe, ec);
      throw RunInputError("output folder '" + dir + "' is not writable (or the disk is full)");
    }
  }
  fs::remove(probe, ec);
  if (!resuming && !force &&
      (fs::exists(dir + "/observables.jsonl") || fs::exists(dir + "/checkpoint.bin")))
    throw RunInputError("output folder '" + dir +
                        "' already holds a run: resume it with --resume " + dir +
                        ", overwrite it with --force, or choose another --out");
}

namespace {

json headerJson(const Scene& scene, const Simulation& sim, const json& startedFrom,
                double dumpEvery, bool dumpContacts) {
  json h;
  h["shearlab_log"] = 1;
  h["version"] = kVersion;
  h["scene"] = scene.name;
  h["description"] = scene.description;
  h["scene_hash"] = sceneHash(scene);
  h["parameters"] = sceneToJson(scene);
  h["derived"] = {{"k_n", scene.kn()},
                  {"k_t", scene.kt()},
                  {"c_d", kDragCoefficient},
                  {"gamma_dot", scene.gammaDot()},
                  {"dt", scene.dt()},
                  {"steps_per_strain", scene.stepsPerStrain()},
                  {"Lx", boxWidth(scene)},
                  {"free_disks", scene.N},
                  {"grains", sim.state().p.size()}};
  h["units"] = {{"length", "mean diameter D"},
                {"stress", "imposed pressure p"},
                {"time", "eta0 / p"},
                {"viscosity", "eta0"}};
  h["observables"] = observableDescriptions();
  h["started_from"] = startedFrom;  // null: prepared from scratch
  // Read back by a resume, which continues the trajectory with the same spacing.
  h["trajectory"] =
      dumpEvery > 0 ? json{{"file", "trajectory.xyz"}, {"dump_every", dumpEvery}} : json(nullptr);
  if (dumpEvery > 0 && dumpContacts) h["trajectory"]["contacts"] = "trajectory.contacts";
  return h;
}

// A run folder's checkpoint with the scene it belongs to, checked against its hash.
struct SavedRun {
  CheckpointFile file;
  Scene scene;
  std::unique_ptr<Simulation> sim;
};

SavedRun loadSavedRun(const std::string& dir, const char* verb, bool force, int threads) {
  const std::string what = std::string("cannot ") + verb + ": ";
  if (!fs::is_directory(dir))
    throw RunInputError(what + "'" + dir + "' is not a folder holding a run");
  SavedRun r;
  const std::string file = dir + "/checkpoint.bin";
  try {
    r.file = readCheckpoint(file);
  } catch (const CheckpointError& e) {
    throw RunInputError(what + e.what());
  }
  if (r.file.header.version != kVersion && !force)
    throw RunInputError(what + "'" + dir + "' was written by shearlab " + r.file.header.version +
                        ", this is " + kVersion + " (--force to try anyway)");
  json sceneJson;
  try {
    sceneJson = json::parse(r.file.header.sceneJson);
  } catch (const json::parse_error&) {
    throw RunInputError(what + "the checkpoint's scene is not valid JSON");
  }
  const std::string name = sceneJson.value("name", "scene");
  sceneJson.erase("name");
  Scene base;
  base.name = name;
  try {
    r.scene = recordedSceneFromJson(sceneJson, file, base, r.file.header.sceneHash);
  } catch (const PresetError& e) {
    throw RunInputError(what + e.what());
  }
  if (sceneHash(r.scene) != r.file.header.sceneHash)
    throw RunInputError(
        what + "the checkpoint's scene does not match its hash (shearlab " + r.file.header.version +
        " wrote it: the file is damaged, or a default has changed since for a field "
        "it left unset; continue the run with that shearlab, or start it "
        "again)");
  BinaryReader reader(r.file.payload.data(), r.file.payload.size());
  try {
    r.sim = Simulation::restore(r.scene, reader, threads);
  } catch (const CheckpointError& e) {
    throw RunInputError(what + e.what());
  }
  return r;
}

// The scene hash the log ends with: the header's, or that of its last parameter edit among
// the first `bytes` bytes (what a checkpoint covered).
std::string sceneHashAtEndOfLog(const std::string& path, int64_t bytes) {
  std::ifstream f(path);
  std::string line, hash;
  int64_t read = 0;
  bool first = true;
  while (read < bytes && std::getline(f, line)) {
    read += static_cast<int64_t>(line.size()) + 1;
    if (first) {
      first = false;
      hash = json::parse(line).value("scene_hash", "");
      continue;
    }
    if (line.find("\"event\"") == std::string::npos) continue;  // samples: skip cheaply
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.value("type", "") == "event" && j.contains("scene_hash"))
      hash = j.at("scene_hash").get<std::string>();
  }
  return hash;
}

}  // namespace

SteadyCriteria criteriaOf(const Scene& s) {
  SteadyCriteria c;
  c.transientBlock = s.transient_block;
  c.errorBlock = s.error_block;
  return c;
}

void checkMemory(const Scene& s) {
  const double need = estimatedMemoryBytes(s), have = availableMemoryBytes();
  if (have > 0 && need > 0.8 * have) {
    std::ostringstream m;
    m.precision(3);
    m << "field 'N' = " << s.N << " would need about " << need / 1e9 << " GB of memory, but only "
      << have / 1e9 << " GB are available: lower N";
    throw RunInputError(m.str());
  }
}

Run::~Run() = default;

std::unique_ptr<Run> Run::create(const Scene& scene, const RunStart& start) {
  checkMemory(scene);
  prepareOutputFolder(start.folder, false, start.force);
  std::unique_ptr<Run> run(new Run);
  run->folder_ = start.folder;
  std::error_code ec;
  for (const char* stale :
       {"checkpoint.bin", "summary.json", "profiles.json", "trajectory.xyz", "trajectory.contacts"})
    fs::remove(run->path(stale), ec);
  const int threads = std::max(1, start.threads);
  json startedFrom = nullptr;
  if (start.warmFrom.empty()) {
    run->sim_ = std::make_unique<Simulation>(scene, threads);
  } else {
    SavedRun source = loadSavedRun(start.warmFrom, "warm-start", start.force, 1);
    try {
      run->sim_ = std::make_unique<Simulation>(scene, source.sim->state(), threads);
    } catch (const std::invalid_argument& e) {
      throw RunInputError(e.what());
    }
    startedFrom = {{"run", fs::absolute(start.warmFrom).lexically_normal().string()},
                   {"scene", source.scene.name},
                   {"scene_hash", source.file.header.sceneHash},
                   {"strain", source.sim->strain()},
                   {"J", source.scene.J},
                   {"mu_p", source.scene.mu_p}};
  }
  if (start.threads == 0)
    run->sim_->setThreads(
        recommendedThreads(run->sim_->state().p.size(), std::max(1, omp_get_max_threads())));
  run->log_.emplace(ObservableLog::create(
      run->path("observables.jsonl"),
      headerJson(scene, *run->sim_, startedFrom, start.dumpEvery, start.dumpContacts)));
  run->startedAt_ = run->lastCheckpointAt_ = nowSeconds();
  run->trajectoryContacts_ = start.dumpContacts;
  run->startTrajectory(start.dumpEvery, false);
  run->schedule_ = parseSchedule(scene);
  return run;
}

std::unique_ptr<Run> Run::resume(const std::string& folder, bool force, int threads) {
  if (!fs::is_directory(folder))
    throw RunInputError("cannot resume: '" + folder + "' is not a folder holding a run");
  prepareOutputFolder(folder, true, force);
  SavedRun saved = loadSavedRun(folder, "resume", force, std::max(1, threads));
  const CheckpointFile& ck = saved.file;
  std::unique_ptr<Run> run(new Run);
  run->folder_ = folder;
  const std::string logPath = run->path("observables.jsonl");
  std::string logHash;
  double dumpEvery = 0;
  try {
    const json header = readObservableLogHeader(logPath);
    const json trajectory = header.value("trajectory", json());
    if (trajectory.is_object()) dumpEvery = trajectory.value("dump_every", 0.0);
    run->trajectoryContacts_ = trajectory.is_object() && trajectory.contains("contacts");
    logHash = sceneHashAtEndOfLog(logPath, ck.header.logBytes);
  } catch (const std::exception& e) {
    throw RunInputError(std::string("cannot resume: ") + e.what());
  }
  if (logHash != ck.header.sceneHash && !force)
    throw RunInputError("cannot resume: observables.jsonl belongs to scene " + logHash +
                        " but the checkpoint to " + ck.header.sceneHash +
                        " (--force to resume anyway)");
  if (static_cast<int64_t>(fs::file_size(logPath)) < ck.header.logBytes)
    throw RunInputError("cannot resume: observables.jsonl is shorter than the checkpoint expects");
  run->sim_ = std::move(saved.sim);
  if (threads == 0)
    run->sim_->setThreads(
        recommendedThreads(run->sim_->state().p.size(), std::max(1, omp_get_max_threads())));
  run->priorSeconds_ = ck.header.wallSeconds;
  run->log_.emplace(ObservableLog::resume(logPath, ck.header.logBytes));
  run->lastCheckpointWhere_ = run->path("checkpoint.bin");
  run->startedAt_ = run->lastCheckpointAt_ = nowSeconds();
  run->startTrajectory(dumpEvery, true);
  run->schedule_ = parseSchedule(run->sim_->scene());
  run->skipScheduleDone();
  run->lastEditStrain_ = run->schedule_.empty() || run->nextScheduled_ == 0
                             ? 0.0
                             : run->schedule_[run->nextScheduled_ - 1].strain;
  return run;
}

double Run::wallSeconds() const {
  return priorSeconds_ + nowSeconds() - startedAt_;
}

void Run::checkpoint() {
  CheckpointHeader h;
  h.version = kVersion;
  h.sceneHash = sceneHash(sim_->scene());
  h.sceneJson = sceneToJson(sim_->scene()).dump();
  h.logBytes = log_->bytes();
  h.wallSeconds = wallSeconds();
  writeCheckpoint(path("checkpoint.bin"), h, *sim_);
  lastCheckpointAt_ = nowSeconds();
  std::ostringstream m;
  m << path("checkpoint.bin") << " (" << sim_->status() << ")";
  lastCheckpointWhere_ = m.str();
}

RunEvents Run::advance(int64_t maxSteps) {
  RunEvents events;
  for (int64_t k = 0; k < maxSteps && !sim_->done(); ++k) {
    const bool preparing = !sim_->shearing();
    sim_->step();
    if (preparing && sim_->phase() == Phase::Shear) events.shearStarted = true;
    if (auto bad = checkStep(*sim_)) {
      events.failure = *bad;
      return events;
    }
    if (sim_->sampleDue()) {
      const Sample& s = sim_->takeSample();
      if (auto bad = checkState(*sim_)) {
        events.failure = *bad;
        return events;
      }
      log_->write(s);
      if (auto sizes = sim_->takeRigidSizes())
        log_->writeEvent({{"event", "rigid_sizes"},
                          {"step", sizes->step},
                          {"strain", sizes->strain},
                          {"bin_lower", sizes->lower},
                          {"counts", sizes->counts}});
      ++events.samples;
      stopIfSteady(events);
    }
    applyScheduleIfDue();
    frameIfDue();
    trajectoryIfDue();
    keepIfDue();
    if ((++stepsSinceClock_ & 255) == 0 &&
        nowSeconds() - lastCheckpointAt_ > sim_->scene().checkpoint_seconds)
      checkpoint();
    if (events.shearStarted) break;  // callers see strain 0 (progress, the window)
  }
  events.done = sim_->done();
  return events;
}

// until_steady: the criterion is judged every error block once a window could hold enough
// blocks; the first time it holds, the shear ends at this sample.
void Run::stopIfSteady(RunEvents& events) {
  const Scene& scene = sim_->scene();
  if (!scene.until_steady || sim_->inPreshear() || nextScheduled_ < schedule_.size()) return;
  const SteadyCriteria c = criteriaOf(scene);
  if (nextSteadyCheck_ == 0) nextSteadyCheck_ = scene.preshear_strain + c.minBlocks * c.errorBlock;
  if (sim_->strain() + 1e-9 < nextSteadyCheck_) return;
  nextSteadyCheck_ = sim_->strain() + c.errorBlock;
  if (!analyseSteadyState(samplesSinceLastEdit(), c).reached) return;
  sim_->stopShear();
  events.steadyReached = true;
  if (onMessage) {
    std::ostringstream m;
    m.precision(3);
    m << "shearlab: steady state reached at strain " << sim_->strain() << " (until_steady)";
    onMessage(m.str());
  }
}

void Run::setParameter(const std::string& field, const json& value, const std::string& source) {
  const FieldSpec* f = findField(field);
  if (!f) {
    const std::string near = nearestFieldName(field);
    throw RunInputError("unknown field '" + field + "'" +
                        (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  if (!f->editable)
    throw RunInputError("field '" + field +
                        "' cannot change while the run steps (it defines the particles, the box "
                        "or the start): start a new run with it");
  const Scene before = sim_->scene();
  Scene next;
  try {
    next = sceneFromJson(json{{field, value}}, "edit of '" + field + "'", before);
  } catch (const PresetError& e) {
    throw RunInputError(e.what());
  }
  next.name = before.name;
  try {
    sim_->changeParameters(next);
  } catch (const std::invalid_argument& e) {
    throw RunInputError(e.what());
  }
  lastEditStrain_ = sim_->strain();
  const json all = sceneToJson(next), old = sceneToJson(before);
  log_->writeEvent({{"event", "set"},
                    {"time", sim_->state().time},
                    {"step", sim_->state().step},
                    {"phase", phaseName(sim_->phase())},
                    {"prep_step", sim_->prepSteps()},
                    {"strain", sim_->strain()},
                    {"field", field},
                    {"old", old.at(field)},
                    {"new", all.at(field)},
                    {"source", source},
                    {"scene_hash", sceneHash(next)}});
}

std::vector<Sample> Run::samplesSinceLastEdit() const {
  if (lastEditStrain_ <= 0) return sim_->samples();
  std::vector<Sample> since;
  for (const Sample& s : sim_->samples())
    if (s.strain > lastEditStrain_ + 1e-12) since.push_back(s);
  return since;
}

void Run::skipScheduleDone() {
  nextScheduled_ = 0;
  if (!sim_->shearing()) return;
  while (nextScheduled_ < schedule_.size() &&
         schedule_[nextScheduled_].strain <= sim_->strain() + 1e-12)
    ++nextScheduled_;
}

void Run::applyScheduleIfDue() {
  while (nextScheduled_ < schedule_.size() && sim_->shearing() &&
         sim_->strain() + 1e-12 >= schedule_[nextScheduled_].strain) {
    const ScheduledEdit& e = schedule_[nextScheduled_++];
    setParameter(e.field, e.value, "schedule");
    if (onMessage)
      onMessage("shearlab: schedule: " + e.field + " = " + e.value.dump() + " at strain " +
                std::to_string(sim_->strain()));
  }
}

void Run::setFrames(std::unique_ptr<SnapshotSink> sink, double everyStrain) {
  frames_ = std::move(sink);
  const Scene& s = sim_->scene();
  framesEverySteps_ = std::max<int64_t>(1, std::llround(everyStrain / (s.gammaDot() * s.dt())));
  nextFrameStep_ =
      sim_->shearing() ? (sim_->state().step / framesEverySteps_ + 1) * framesEverySteps_ : 0;
  frameIfDue();  // a run resumed at the start of shear, or one prepared by a checkpoint
}

int64_t Run::nextFrameIndex() const {
  return framesEverySteps_ ? nextFrameStep_ / framesEverySteps_ : 0;
}

void Run::frameIfDue() {
  if (!frames_ || !sim_->shearing()) return;
  if (sim_->state().step < nextFrameStep_) return;
  frames_->submit(sim_->snapshot());
  nextFrameStep_ += framesEverySteps_;
}

// dump_every: frames of DIR/trajectory.xyz; a resumed run first cuts the file back to the
// frames written up to its checkpoint's step, then continues the same series.
void Run::startTrajectory(double dumpEvery, bool resuming) {
  trajectoryEvery_ = dumpEvery;
  if (!(dumpEvery > 0)) return;
  const std::string file = path("trajectory.xyz");
  const int64_t step = sim_->state().step;
  trajectory_.emplace(resuming ? TrajectoryWriter::resume(file, step, trajectoryContacts_)
                               : TrajectoryWriter::create(file, trajectoryContacts_));
  const Scene& s = sim_->scene();
  trajectorySchedule_.emplace(dumpEvery, s.gammaDot() * s.dt(), step, sim_->shearing());
  trajectoryIfDue();
}

void Run::trajectoryIfDue() {
  if (!trajectory_ || !trajectorySchedule_->due(sim_->state().step, sim_->shearing())) return;
  trajectory_->append(*sim_->snapshot());
  trajectorySchedule_->advance();
}

void Run::finishFrames() {
  if (frames_) frames_->finish();
}

RunResult Run::finish() {
  RunResult r;
  const Scene& scene = sim_->scene();
  // The steady state of the parameters the run ends with: what followed their last change.
  r.steady = analyseSteadyState(samplesSinceLastEdit(), criteriaOf(scene));
  r.cost.wallSeconds = wallSeconds();
  r.cost.prepSteps = sim_->prepSteps();
  r.cost.shearSteps = sim_->state().step;
  r.cost.particles = static_cast<double>(sim_->state().p.size());
  r.cost.threads = sim_->threads();
  const json summary = summaryJson(scene, r.steady, r.cost, sim_->warnings());
  writeFileAtomically(path("summary.json"), summary.dump(2) + "\n");
  const json profiles = profilesJson(sim_->profiles(), r.steady.startStrain, r.steady.endStrain);
  writeFileAtomically(path("profiles.json"), profiles.dump(2) + "\n");
  const auto snapshot = sim_->snapshot();
  writeExtendedXyz(path("final.xyz"), *snapshot);
  writeContacts(path("final.contacts"), *snapshot);
  checkpoint();
  return r;
}

}  // namespace shearlab
