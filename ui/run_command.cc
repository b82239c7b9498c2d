#include "run_command.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <omp.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_args.h"
#include "engine/analysis/steady_state.h"
#include "engine/checkpoint.h"
#include "engine/guards.h"
#include "engine/io/observable_log.h"
#include "engine/io/preset.h"
#include "engine/io/profiles_json.h"
#include "engine/io/summary.h"
#include "engine/io/trajectory.h"
#include "engine/io/xyz.h"
#include "engine/prepare.h"
#include "engine/simulation.h"
#include "engine/version.h"
#include "progress.h"
#include "render/headless.h"
#include "signals.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::string preset, out, resume, from;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, quiet = false;
  bool frames = false;
  double framesEvery = 0.1;  // strain between frames
  double dumpEvery = 0;      // strain between trajectory frames; 0: no trajectory
  FrameSettings frame;
  bool frameOptionsGiven = false;
};

// The parser fills `o`; cross-option checks run after parsing, so conflicts are usage errors
// too (exit 2 with the usage line).
ArgParser runParser(RunOptions& o) {
  ArgParser p(
      "run",
      "shearlab run PRESET [--out DIR] [--set key=value]... [--threads N] [--force]\n"
      "                           [--quiet] [--from RUN_DIR] [--dump-every STRAIN]\n"
      "                           [--frames [--frames-every STRAIN] [--size WxH] "
      "[--color MODE]]\n"
      "       shearlab run --resume DIR [--threads N] [--force] [--quiet]",
      "Runs a preset (a JSON scene, presets/*.json) headless and writes DIR/observables.jsonl,\n"
      "summary.json, profiles.json, final.xyz, final.contacts and checkpoint.bin.");
  p.positional("PRESET", "the scene: a preset file (shearlab schema lists its fields)", &o.preset,
               false)
      .option("--out", "DIR", "output folder (default runs/NAME of the preset)", &o.out, "-o")
      .option("--set", "KEY=VALUE", "override a preset field (repeatable)",
              [&o](const std::string& v) { o.sets.push_back(v); })
      .option("--resume", "DIR", "continue the interrupted run in DIR exactly where it stopped",
              &o.resume)
      .option("--from", "RUN_DIR",
              "warm start from another run's final state (same N), pre-shear first", &o.from)
      .option("--threads", "N", "OpenMP threads (default: one per 3000 grains, at most the cores)",
              [&o](const std::string& v) { o.threads = parseInteger("--threads", v, 1, 1024); })
      .flag("--force", "overwrite a run in DIR; resume a checkpoint of another version", &o.force)
      .flag("--quiet", "no progress on stderr", &o.quiet, "-q")
      .option("--dump-every", "STRAIN",
              "append a frame to DIR/trajectory.xyz every STRAIN of shear (extended XYZ)",
              [&o](const std::string& v) {
                o.dumpEvery = parseNumber("--dump-every", v, 1e-12, 1e4, "a strain in (0, 10000]");
              })
      .flag("--frames", "PNG frames in DIR/frames, drawn off-screen", &o.frames)
      .option("--frames-every", "STRAIN", "strain between frames (default 0.1)",
              [&o](const std::string& v) {
                o.framesEvery =
                    parseNumber("--frames-every", v, 1e-12, 1e4, "a strain in (0, 10000]");
                o.frameOptionsGiven = true;
              })
      .option("--size", "WxH", "frame size in pixels (default 1024x1024)",
              [&o](const std::string& v) {
                if (!parseFrameSize(v, o.frame.width, o.frame.height))
                  throw UsageError("--size must be WxH with sides in [" +
                                   std::to_string(kMinFrameSide) + ", " +
                                   std::to_string(kMaxFrameSide) + "], got '" + v + "'");
                o.frameOptionsGiven = true;
              })
      .option("--color", "MODE", "frame colour mode (default contacts; see shearlab render --help)",
              [&o](const std::string& v) {
                o.frame.color = v;
                o.frameOptionsGiven = true;
              })
      .check([&o] {
        if (o.resume.empty() == o.preset.empty())
          throw UsageError(o.resume.empty() ? "missing PRESET"
                                            : "give either PRESET or --resume DIR");
        if (!o.resume.empty() && !o.sets.empty())
          throw UsageError("--set cannot change the scene of a run being resumed");
        if (!o.resume.empty() && o.dumpEvery > 0)
          throw UsageError("--dump-every is fixed when a run starts; a resumed run keeps its own");
        if (!o.resume.empty() && !o.from.empty())
          throw UsageError(
              "--from starts a new run from another run's state; a resumed run has its own");
        if (o.frameOptionsGiven && !o.frames)
          throw UsageError("--frames-every, --size and --color need --frames");
        if (o.frames) {
          const std::string problem = checkFrameSettings(o.frame);
          if (!problem.empty()) throw UsageError("--frames: " + problem);
        }
        if (!o.resume.empty()) o.out = o.resume;
        if (o.out.empty()) o.out = "runs/" + fs::path(o.preset).stem().string();
      })
      .epilog(
          "examples:\n"
          "  shearlab run presets/demo.json --set mu_p=0.1 --set J=0.003\n"
          "  shearlab run presets/demo.json --dump-every 0.5 --frames --color rotation\n"
          "  shearlab run --resume runs/demo\n"
          "exit codes: 0 done, 1 I/O failure, 2 bad input (nothing run), 3 numerical failure,\n"
          "130 / 143 stopped by SIGINT / SIGTERM (checkpoint written; continue with --resume)\n");
  return p;
}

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

void checkMemory(const Scene& s) {
  const double need = estimatedMemoryBytes(s), have = availableMemoryBytes();
  if (have > 0 && need > 0.8 * have) {
    std::ostringstream m;
    m.precision(3);
    m << "field 'N' = " << s.N << " would need about " << need / 1e9 << " GB of memory, but only "
      << have / 1e9 << " GB are available: lower N";
    throw BadInput(m.str());
  }
}

void prepareOutputFolder(const std::string& dir, bool resuming, bool force) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw BadInput("cannot create output folder '" + dir + "': " + ec.message());
  if (!fs::is_directory(dir)) throw BadInput("output path '" + dir + "' is not a folder");
  const std::string probe = dir + "/.shearlab-write-test";
  {
    std::ofstream f(probe);
    f << "test\n";
    f.flush();
    if (!f) {
      fs::remove(probe, ec);
      throw BadInput("output folder '" + dir + "' is not writable (or the disk is full)");
    }
  }
  fs::remove(probe, ec);
  if (!resuming && !force &&
      (fs::exists(dir + "/observables.jsonl") || fs::exists(dir + "/checkpoint.bin")))
    throw BadInput("output folder '" + dir + "' already holds a run: resume it with --resume " +
                   dir + ", overwrite it with --force, or choose another --out");
}

json headerJson(const Scene& scene, const Simulation& sim, const json& startedFrom,
                double dumpEvery) {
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
  // Read back by --resume, which continues the trajectory with the same spacing.
  h["trajectory"] =
      dumpEvery > 0 ? json{{"file", "trajectory.xyz"}, {"dump_every", dumpEvery}} : json(nullptr);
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
  if (!fs::is_directory(dir)) throw BadInput(what + "'" + dir + "' is not a folder holding a run");
  SavedRun r;
  const std::string file = dir + "/checkpoint.bin";
  try {
    r.file = readCheckpoint(file);
  } catch (const CheckpointError& e) {
    throw BadInput(what + e.what());
  }
  if (r.file.header.version != kVersion && !force)
    throw BadInput(what + "'" + dir + "' was written by shearlab " + r.file.header.version +
                   ", this is " + kVersion + " (--force to try anyway)");
  json sceneJson;
  try {
    sceneJson = json::parse(r.file.header.sceneJson);
  } catch (const json::parse_error&) {
    throw BadInput(what + "the checkpoint's scene is not valid JSON");
  }
  const std::string name = sceneJson.value("name", "scene");
  sceneJson.erase("name");
  Scene base;
  base.name = name;
  r.scene = sceneFromJson(sceneJson, file, base);
  if (sceneHash(r.scene) != r.file.header.sceneHash)
    throw BadInput(what + "the checkpoint's scene does not match its hash");
  BinaryReader reader(r.file.payload.data(), r.file.payload.size());
  try {
    r.sim = Simulation::restore(r.scene, reader, threads);
  } catch (const CheckpointError& e) {
    throw BadInput(what + e.what());
  }
  return r;
}

class Run {
 public:
  Run(RunOptions o) : opt_(std::move(o)) {}
  int execute();

 private:
  void startNew();
  void resume();
  void checkpoint();
  int finish();
  int failNumerical(const std::string& diagnosis);
  double wallSeconds() const {
    return priorSeconds_ + std::chrono::duration<double>(Clock::now() - started_).count();
  }
  std::string path(const char* name) const { return opt_.out + "/" + name; }
  void startFrames();
  void stopIfSteady();
  void frameIfDue();
  void finishFrames();
  void startTrajectory();
  void trajectoryIfDue();

  RunOptions opt_;
  Scene scene_;
  std::unique_ptr<Simulation> sim_;
  std::optional<ObservableLog> log_;
  Clock::time_point started_ = Clock::now();
  double priorSeconds_ = 0;
  double lastCheckpointStrain_ = -1;
  std::string lastCheckpointWhere_ = "none yet";
  std::unique_ptr<Progress> progress_;
  std::unique_ptr<FrameRecorder> frames_;
  int64_t framesEverySteps_ = 0, nextFrameStep_ = 0;
  std::optional<TrajectoryWriter> trajectory_;
  std::optional<TrajectorySchedule> trajectorySchedule_;
  double nextSteadyCheck_ = 0;  // until_steady: strain of the next look at the criterion
};

SteadyCriteria criteriaOf(const Scene& s) {
  SteadyCriteria c;
  c.transientBlock = s.transient_block;
  c.errorBlock = s.error_block;
  return c;
}

// until_steady: the criterion is judged every error block once a window could hold enough
// blocks; the first time it holds, the shear ends at this sample.
void Run::stopIfSteady() {
  if (!scene_.until_steady || sim_->inPreshear()) return;
  const SteadyCriteria c = criteriaOf(scene_);
  if (nextSteadyCheck_ == 0) nextSteadyCheck_ = scene_.preshear_strain + c.minBlocks * c.errorBlock;
  if (sim_->strain() + 1e-9 < nextSteadyCheck_) return;
  nextSteadyCheck_ = sim_->strain() + c.errorBlock;
  if (!analyseSteadyState(sim_->samples(), c).reached) return;
  sim_->stopShear();
  std::ostringstream m;
  m.precision(3);
  m << "shearlab: steady state reached at strain " << sim_->strain() << " (until_steady)";
  progress_->message(m.str());
}

// Frames at every `framesEvery` of shear strain, from the prepared state (strain 0) on; frame k
// is the state after k * framesEverySteps shear steps, so a resumed run continues the series.
// The settings are kept in DIR/frames/settings.json for --resume.
void Run::startFrames() {
  const std::string dir = path("frames"), settingsFile = dir + "/settings.json";
  if (!opt_.resume.empty() && !opt_.frames && fs::exists(settingsFile)) {
    const json j = json::parse(std::ifstream(settingsFile));
    opt_.frames = true;
    opt_.framesEvery = j.at("every");
    opt_.frame.width = j.at("width");
    opt_.frame.height = j.at("height");
    opt_.frame.color = j.at("color");
    const std::string problem = checkFrameSettings(opt_.frame);
    if (!problem.empty()) throw BadInput("cannot continue the frames: " + problem);
  }
  if (!opt_.frames) return;
  fs::create_directories(dir);
  writeFileAtomically(settingsFile, json{{"every", opt_.framesEvery},
                                         {"width", opt_.frame.width},
                                         {"height", opt_.frame.height},
                                         {"color", opt_.frame.color}}
                                        .dump(2));
  framesEverySteps_ =
      std::max<int64_t>(1, std::llround(opt_.framesEvery / (scene_.gammaDot() * scene_.dt())));
  const bool shearing = sim_->phase() == Phase::Shear || sim_->phase() == Phase::Done;
  nextFrameStep_ = shearing ? (sim_->state().step / framesEverySteps_ + 1) * framesEverySteps_ : 0;
  FrameRecorderOptions o;
  o.firstIndex = nextFrameStep_ / framesEverySteps_;
  // Frames get the cores the engine leaves idle, below the stepping thread's priority, so
  // they slow the run only when they cannot keep up. LP_NUM_THREADS sizes llvmpipe's
  // rasteriser pool (read when the context is made; a user's own setting wins).
  const int spareCores = std::max(1, omp_get_num_procs() - sim_->threads());
  o.writerThreads = spareCores;
  o.background = true;
  ::setenv("LP_NUM_THREADS", std::to_string(spareCores).c_str(), 0);
  Progress* progress = progress_.get();
  o.onFirstWait = [progress] {
    progress->message(
        "shearlab: frames are written more slowly than the run steps; the run waits "
        "for them (no frame is dropped)");
  };
  try {
    frames_ = makePngFrameRecorder(dir, opt_.frame, o);
  } catch (const FramesUnavailable& e) {
    throw BadInput(std::string("--frames: ") + e.what());
  }
}

void Run::frameIfDue() {
  if (!frames_ || (sim_->phase() != Phase::Shear && sim_->phase() != Phase::Done)) return;
  if (sim_->state().step < nextFrameStep_) return;
  frames_->submit(sim_->snapshot());
  nextFrameStep_ += framesEverySteps_;
}

void Run::finishFrames() {
  if (frames_) frames_->finish();
}

bool shearing(const Simulation& sim) {
  return sim.phase() == Phase::Shear || sim.phase() == Phase::Done;
}

// --dump-every: frames of DIR/trajectory.xyz; a resumed run first cuts the file back to the
// frames written up to its checkpoint's step, then continues the same series.
void Run::startTrajectory() {
  if (!(opt_.dumpEvery > 0)) return;
  const std::string file = path("trajectory.xyz");
  const int64_t step = sim_->state().step;
  trajectory_.emplace(opt_.resume.empty() ? TrajectoryWriter::create(file)
                                          : TrajectoryWriter::resume(file, step));
  trajectorySchedule_.emplace(opt_.dumpEvery, scene_.gammaDot() * scene_.dt(), step,
                              shearing(*sim_));
}

void Run::trajectoryIfDue() {
  if (!trajectory_ || !trajectorySchedule_->due(sim_->state().step, shearing(*sim_))) return;
  trajectory_->append(*sim_->snapshot());
  trajectorySchedule_->advance();
}

void Run::startNew() {
  scene_ = loadPreset(opt_.preset);
  for (const auto& s : opt_.sets) applyOverride(scene_, s);
  checkMemory(scene_);
  prepareOutputFolder(opt_.out, false, opt_.force);
  std::error_code ec;
  fs::remove(path("checkpoint.bin"), ec);
  fs::remove(path("summary.json"), ec);
  fs::remove(path("profiles.json"), ec);
  fs::remove(path("trajectory.xyz"), ec);  // --force over a run with --dump-every
  json startedFrom = nullptr;
  if (opt_.from.empty()) {
    sim_ = std::make_unique<Simulation>(scene_, std::max(1, opt_.threads));
  } else {
    SavedRun source = loadSavedRun(opt_.from, "warm-start", opt_.force, 1);
    try {
      sim_ = std::make_unique<Simulation>(scene_, source.sim->state(), std::max(1, opt_.threads));
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }
    startedFrom = {{"run", fs::absolute(opt_.from).lexically_normal().string()},
                   {"scene", source.scene.name},
                   {"scene_hash", source.file.header.sceneHash},
                   {"strain", source.sim->strain()},
                   {"J", source.scene.J},
                   {"mu_p", source.scene.mu_p}};
  }
  log_.emplace(ObservableLog::create(path("observables.jsonl"),
                                     headerJson(scene_, *sim_, startedFrom, opt_.dumpEvery)));
}

void Run::resume() {
  if (!fs::is_directory(opt_.out))
    throw BadInput("cannot resume: '" + opt_.out + "' is not a folder holding a run");
  prepareOutputFolder(opt_.out, true, opt_.force);
  SavedRun saved = loadSavedRun(opt_.out, "resume", opt_.force, std::max(1, opt_.threads));
  const CheckpointFile& ck = saved.file;
  scene_ = saved.scene;
  std::string logHash;
  try {
    const json header = readObservableLogHeader(path("observables.jsonl"));
    logHash = header.value("scene_hash", "");
    const json trajectory = header.value("trajectory", json());
    if (trajectory.is_object()) opt_.dumpEvery = trajectory.value("dump_every", 0.0);
  } catch (const std::exception& e) {
    throw BadInput(std::string("cannot resume: ") + e.what());
  }
  if (logHash != ck.header.sceneHash && !opt_.force)
    throw BadInput("cannot resume: observables.jsonl belongs to scene " + logHash +
                   " but the checkpoint to " + ck.header.sceneHash + " (--force to resume anyway)");
  if (static_cast<int64_t>(fs::file_size(path("observables.jsonl"))) < ck.header.logBytes)
    throw BadInput("cannot resume: observables.jsonl is shorter than the checkpoint expects");
  sim_ = std::move(saved.sim);
  priorSeconds_ = ck.header.wallSeconds;
  log_.emplace(ObservableLog::resume(path("observables.jsonl"), ck.header.logBytes));
  lastCheckpointStrain_ = sim_->strain();
  lastCheckpointWhere_ = path("checkpoint.bin");
}

void Run::checkpoint() {
  CheckpointHeader h;
  h.version = kVersion;
  h.sceneHash = sceneHash(scene_);
  h.sceneJson = sceneToJson(scene_).dump();
  h.logBytes = log_->bytes();
  h.wallSeconds = wallSeconds();
  writeCheckpoint(path("checkpoint.bin"), h, *sim_);
  lastCheckpointStrain_ = sim_->strain();
  std::ostringstream m;
  m << path("checkpoint.bin") << " (" << sim_->status() << ")";
  lastCheckpointWhere_ = m.str();
}

int Run::failNumerical(const std::string& diagnosis) {
  std::cerr << "shearlab: numerical failure: " << diagnosis << "\n"
            << "shearlab: the log " << path("observables.jsonl") << " is complete up to the last "
            << "sample; last good checkpoint: " << lastCheckpointWhere_ << "\n";
  return kExitNumerical;
}

int Run::finish() {
  const SteadyState steady = analyseSteadyState(sim_->samples(), criteriaOf(scene_));
  RunCost cost;
  cost.wallSeconds = wallSeconds();
  cost.prepSteps = sim_->prepSteps();
  cost.shearSteps = sim_->state().step;
  cost.particles = static_cast<double>(sim_->state().p.size());
  cost.threads = sim_->threads();
  const json summary = summaryJson(scene_, steady, cost, sim_->warnings());
  writeFileAtomically(path("summary.json"), summary.dump(2) + "\n");
  const json profiles = profilesJson(sim_->profiles(), steady.startStrain, steady.endStrain);
  writeFileAtomically(path("profiles.json"), profiles.dump(2) + "\n");
  const auto snapshot = sim_->snapshot();
  writeExtendedXyz(path("final.xyz"), *snapshot);
  writeContacts(path("final.contacts"), *snapshot);
  checkpoint();

  auto show = [&](const char* name) {
    const auto it = steady.values.find(name);
    if (it == steady.values.end()) return;
    std::printf("  %-16s %12.5g +- %.2g\n", name, it->second.mean, it->second.error);
  };
  std::printf("shearlab: %s finished: %s\n", scene_.name.c_str(), opt_.out.c_str());
  for (const auto& line : steadyStateReport(steady)) std::printf("  %s\n", line.c_str());
  for (const char* name : {"mu", "phi", "J", "L", "L_T", "L_R", "chi", "z"}) show(name);
  std::printf("  %-16s %12.3g\n", "energy_residual", steady.energyResidual);
  std::printf("  %-16s %12.3g  (%.1f s on %d thread%s)\n", "particle-steps/s",
              cost.particleStepsPerSecond(), cost.wallSeconds, cost.threads,
              cost.threads == 1 ? "" : "s");
  for (const auto& w : sim_->warnings()) std::printf("  warning: %s\n", w.c_str());
  return kExitOk;
}

int Run::execute() {
  if (opt_.resume.empty())
    startNew();
  else
    resume();
  if (opt_.threads == 0)  // not given: as many as the system size makes worthwhile
    sim_->setThreads(recommendedThreads(sim_->state().p.size(), omp_get_max_threads()));
  if (sim_->done()) {
    std::fprintf(stderr, "shearlab: the run in %s is already complete; rewriting its summary\n",
                 opt_.out.c_str());
    return finish();
  }
  installStopHandlers();
  progress_ = std::make_unique<Progress>(!opt_.quiet, ::isatty(STDERR_FILENO) != 0);
  startFrames();
  startTrajectory();
  frameIfDue();  // a run resumed at the start of shear, or one prepared by a checkpoint
  trajectoryIfDue();
  auto lastCheckpoint = Clock::now();
  int64_t steps = 0;
  while (!sim_->done()) {
    sim_->step();
    if (auto bad = checkStep(*sim_)) return failNumerical(*bad);
    if (sim_->sampleDue()) {
      const Sample& s = sim_->takeSample();
      if (auto bad = checkState(*sim_)) return failNumerical(*bad);
      log_->write(s);
      stopIfSteady();
    }
    frameIfDue();
    trajectoryIfDue();
    if (const int sig = stopSignal()) {
      finishFrames();
      checkpoint();
      progress_->message("shearlab: stopped by signal " + std::to_string(sig) + " (" +
                         sim_->status() +
                         "); checkpoint written. Continue with: shearlab run --resume " + opt_.out);
      return kExitInterrupted + (sig == SIGTERM ? 13 : 0);
    }
    if ((++steps & 255) == 0 &&
        std::chrono::duration<double>(Clock::now() - lastCheckpoint).count() >
            scene_.checkpoint_seconds) {
      checkpoint();
      lastCheckpoint = Clock::now();
    }
    progress_->update(*sim_);
  }
  finishFrames();
  progress_->finish(*sim_);
  return finish();
}

}  // namespace

namespace {

int runWith(RunOptions o) {
  try {
    return Run(std::move(o)).execute();
  } catch (const BadInput& e) {
    std::cerr << "shearlab: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const PresetError& e) {
    std::cerr << "shearlab: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const SceneError& e) {
    std::cerr << "shearlab: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "shearlab: error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace

int runCommand(const std::vector<std::string>& args) {
  RunOptions o;
  const ArgParser parser = runParser(o);
  return runParsed(parser, args, [&] { return runWith(std::move(o)); });
}

}  // namespace shearlab
