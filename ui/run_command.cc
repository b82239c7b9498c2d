#include "run_command.h"

#include <sys/stat.h>
#include <unistd.h>

#include <omp.h>
#include <algorithm>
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
#include "engine/io/checkpoint.h"
#include "engine/io/preset.h"
#include "engine/physics/prepare.h"
#include "engine/physics/simulation.h"
#include "engine/run/estimate.h"
#include "engine/run/faster_route.h"
#include "engine/run/run.h"
#include "engine/run/sweep_plan.h"
#include "preset_lookup.h"
#include "progress.h"
#include "render/headless.h"
#include "signals.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::string preset, out, resume, from;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, quiet = false;
  bool frames = false;
  double framesEvery = 0.1;   // strain between frames
  double dumpEvery = 0;       // strain between trajectory frames; 0: no trajectory
  bool dumpContacts = false;  // each trajectory frame's contacts in DIR/trajectory.contacts
  FrameSettings frame;
  bool frameOptionsGiven = false;
};

// The parser fills `o`; cross-option checks run after parsing, so conflicts are usage errors
// too (exit 2 with the usage line).
ArgParser runParser(RunOptions& o) {
  ArgParser p(
      "run",
      "shearlab run PRESET [--out DIR] [--set key=value]... [--threads N] [--force]\n"
      "                           [--quiet] [--from RUN_DIR] [--dump-every STRAIN "
      "[--dump-contacts]]\n"
      "                           [--frames [--frames-every STRAIN] [--size WxH] "
      "[--color MODE]]\n"
      "       shearlab run --resume DIR [--threads N] [--force] [--quiet]",
      "Runs a preset (a JSON scene, presets/*.json) headless and writes DIR/observables.jsonl,\n"
      "summary.json, profiles.json, final.xyz, final.contacts and checkpoint.bin.");
  p.positional("PRESET",
               "a preset file, or a name: demo is ./presets/demo.json, else the installed one",
               &o.preset, false)
      .option("--out", "DIR", "output folder (default runs/NAME of the preset)", &o.out, "-o")
      .option("--set", "KEY=VALUE", "override a preset field (repeatable)",
              [&o](const std::string& v) { o.sets.push_back(v); })
      .option("--resume", "DIR", "continue the interrupted run in DIR exactly where it stopped",
              &o.resume)
      .option("--from", "RUN_DIR",
              "warm start from another run's final state (same N), pre-shear first", &o.from)
      .option("--threads", "N", "worker threads (default: one per 3000 grains, at most the cores)",
              [&o](const std::string& v) { o.threads = parseInteger("--threads", v, 1, 1024); })
      .flag("--force", "overwrite a run in DIR; resume a checkpoint of another version", &o.force)
      .flag("--quiet", "no progress on stderr", &o.quiet, "-q")
      .option("--dump-every", "STRAIN",
              "append a frame to DIR/trajectory.xyz every STRAIN of shear (extended XYZ)",
              [&o](const std::string& v) {
                o.dumpEvery = parseNumber("--dump-every", v, 1e-12, 1e4, "a strain in (0, 10000]");
              })
      .flag("--dump-contacts",
            "with --dump-every: each frame's contacts too, one block per frame in "
            "DIR/trajectory.contacts",
            &o.dumpContacts)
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
        if (!o.resume.empty() && (o.dumpEvery > 0 || o.dumpContacts))
          throw UsageError(
              "--dump-every and --dump-contacts are fixed when a run starts; a resumed run "
              "keeps its own");
        if (o.dumpContacts && !(o.dumpEvery > 0))
          throw UsageError("--dump-contacts needs --dump-every STRAIN");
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
          "  shearlab run demo --set mu_p=0.1 --set J=0.003   (presets/demo.json, or installed)\n"
          "  shearlab run presets/demo.json --dump-every 0.5 --frames --color rotation\n"
          "  shearlab run --resume runs/demo\n"
          "exit codes: 0 done, 1 I/O failure, 2 bad input (nothing run), 3 numerical failure,\n"
          "130 / 143 stopped by SIGINT / SIGTERM (checkpoint written; continue with --resume)\n");
  return p;
}

// The renderer's frame recorder behind the engine's SnapshotSink.
class RecorderSink final : public SnapshotSink {
 public:
  explicit RecorderSink(std::unique_ptr<FrameRecorder> r) : recorder_(std::move(r)) {}
  void submit(std::shared_ptr<const Snapshot> s) override { recorder_->submit(std::move(s)); }
  void finish() override { recorder_->finish(); }

 private:
  std::unique_ptr<FrameRecorder> recorder_;
};

// The command line around an engine Run: options, progress, signals, the frame recorder.
class RunCommand {
 public:
  explicit RunCommand(RunOptions o) : opt_(std::move(o)) {}
  int execute();

 private:
  void startFrames();
  int finish();
  int failNumerical(const std::string& diagnosis);

  RunOptions opt_;
  std::unique_ptr<Run> run_;
  std::unique_ptr<Progress> progress_;
};

// Frames at every `framesEvery` of shear strain; the settings are kept in
// DIR/frames/settings.json for --resume.
void RunCommand::startFrames() {
  const std::string dir = run_->path("frames"), settingsFile = dir + "/settings.json";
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
  const Scene& scene = run_->scene();
  const int64_t every =
      std::max<int64_t>(1, std::llround(opt_.framesEvery / (scene.gammaDot() * scene.dt())));
  const Simulation& sim = run_->simulation();
  FrameRecorderOptions o;
  o.firstIndex = sim.shearing() ? sim.state().step / every + 1 : 0;
  // Frames get the cores the engine leaves idle, below the stepping thread's priority, so
  // they slow the run only when they cannot keep up. LP_NUM_THREADS sizes llvmpipe's
  // rasteriser pool (read when the context is made; a user's own setting wins).
  const int spareCores = std::max(1, omp_get_num_procs() - sim.threads());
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
    run_->setFrames(std::make_unique<RecorderSink>(makePngFrameRecorder(dir, opt_.frame, o)),
                    opt_.framesEvery);
  } catch (const FramesUnavailable& e) {
    throw BadInput(std::string("--frames: ") + e.what());
  }
}

int RunCommand::failNumerical(const std::string& diagnosis) {
  std::cerr << "shearlab: numerical failure: " << diagnosis << "\n"
            << "shearlab: the log " << run_->path("observables.jsonl")
            << " is complete up to the last sample; last good checkpoint: "
            << run_->lastCheckpoint() << "\n";
  return kExitNumerical;
}

int RunCommand::finish() {
  const RunResult r = run_->finish();
  const SteadyState& steady = r.steady;
  auto show = [&](const char* name) {
    const auto it = steady.values.find(name);
    if (it == steady.values.end()) return;
    std::printf("  %-16s %12.5g +- %.2g\n", name, it->second.mean, it->second.error);
  };
  std::printf("shearlab: %s finished: %s\n", run_->scene().name.c_str(), opt_.out.c_str());
  for (const auto& line : steadyStateReport(steady)) std::printf("  %s\n", line.c_str());
  for (const char* name : {"mu", "phi", "J", "L", "L_T", "L_R", "chi", "z"}) show(name);
  std::printf("  %-16s %12.3g\n", "energy_residual", steady.energyResidual);
  std::printf("  %-16s %12.3g  (%.1f s on %d thread%s)\n", "particle-steps/s",
              r.cost.particleStepsPerSecond(), r.cost.wallSeconds, r.cost.threads,
              r.cost.threads == 1 ? "" : "s");
  for (const auto& w : run_->simulation().warnings()) std::printf("  warning: %s\n", w.c_str());
  return kExitOk;
}

// Long runs say what they will cost before any work (`shearlab estimate` for any run).
static void printEstimateIfLong(const Scene& scene, int threads) {
  constexpr double kLongParticleSteps = 2e9;  // about a minute on one core
  // An implicit step costs ~40-90 explicit ones (1.2-2.5 ms per step of 1,000 disks at
  // dt_factor 10-30 against 0.03 ms, docs/accuracy.md): its runs count as long at 60x fewer
  // particle-steps.
  // An adaptive explicit step of dt_factor F takes about F / 0.2 substeps (dt lambda_max = 1).
  double stepCost = scene.implicit() ? 60.0 : 1.0;
  if (scene.adaptive_dt && !scene.implicit()) stepCost = std::max(1.0, scene.dt_factor / 0.2);
  const CostEstimate rough = estimateCost(scene, 2e7, threads);
  if (double(rough.prepSteps + rough.shearSteps) * rough.grains * stepCost < kLongParticleSteps)
    return;
  const CostEstimate e = estimateCost(scene, measureRateOneThread(scene), threads);
  std::fprintf(stderr, "shearlab: estimate: %s\n", describeCost(e).c_str());
  if (const auto route = fasterRoute(scene))
    for (const std::string& line : routeNotice(*route))
      std::fprintf(stderr, "shearlab: %s\n", line.c_str());
}

int RunCommand::execute() {
  // Before the run folder exists: a stop that comes while the run is set up (a sweep
  // forwards its SIGTERM to a point that has just started) still ends in a checkpoint.
  installStopHandlers();
  try {
    if (opt_.resume.empty()) {
      std::string file;
      try {
        file = resolvePreset(opt_.preset);
      } catch (const PresetNotFound& e) {
        throw BadInput(e.what());
      }
      if (isSweepFile(file))
        throw BadInput(file + " is a sweep (many runs): run it with shearlab sweep " + file);
      Scene scene = loadPreset(file);
      applyOverrides(scene, opt_.sets);
      RunStart start;
      start.folder = opt_.out;
      start.force = opt_.force;
      start.threads = opt_.threads;
      start.warmFrom = opt_.from;
      start.dumpEvery = opt_.dumpEvery;
      start.dumpContacts = opt_.dumpContacts;
      run_ = Run::create(scene, start);
      printEstimateIfLong(run_->scene(), run_->simulation().threads());
    } else {
      run_ = Run::resume(opt_.out, opt_.force, opt_.threads);
    }
  } catch (const RunInputError& e) {
    throw BadInput(e.what());
  }
  if (run_->simulation().done()) {
    std::fprintf(stderr, "shearlab: the run in %s is already complete; rewriting its summary\n",
                 opt_.out.c_str());
    return finish();
  }
  progress_ = std::make_unique<Progress>(!opt_.quiet, ::isatty(STDERR_FILENO) != 0);
  Progress* progress = progress_.get();
  run_->onMessage = [progress](const std::string& line) { progress->message(line); };
  startFrames();
  // Batches short enough that a signal, the progress bar and a checkpoint come promptly.
  constexpr int64_t kBatch = 64;
  while (!run_->simulation().done()) {
    const RunEvents events = run_->advance(kBatch);
    if (events.failure) return failNumerical(*events.failure);
    if (const int sig = stopSignal()) {
      run_->finishFrames();
      run_->checkpoint();
      progress_->message("shearlab: stopped by signal " + std::to_string(sig) + " (" +
                         run_->simulation().status() +
                         "); checkpoint written. Continue with: shearlab run --resume " + opt_.out);
      return kExitInterrupted + (sig == SIGTERM ? 13 : 0);
    }
    progress_->update(run_->simulation());
  }
  run_->finishFrames();
  progress_->finish(run_->simulation());
  return finish();
}

}  // namespace

namespace {

int runWith(RunOptions o) {
  try {
    return RunCommand(std::move(o)).execute();
  } catch (const BadInput& e) {
    std::cerr << "shearlab: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const RunInputError& e) {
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
