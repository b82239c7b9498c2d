// shearlab-gui: the interactive workbench (`shearlab gui` runs this executable). Its own
// program because it links GLFW and the system's libGL, never OSMesa (docs/rendering.md).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "engine/io/preset.h"
#include "engine/run/engine_thread.h"
#include "engine/run/estimate.h"
#include "engine/run/faster_route.h"
#include "frame_stats.h"
#include "gui_script.h"
#include "ui/cli_args.h"
#include "ui/preset_lookup.h"
#include "ui/run_command.h"
#include "ui/signals.h"
#include "workbench.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxFramesPerSecond = 60;

struct GuiOptions {
  std::string source, out, script, presets, stats;
  std::vector<std::string> sets;
  int threads = 0, width = 1600, height = 1000;
  bool paused = false, force = false;
};

bool parseWindowSize(const std::string& text, int& width, int& height) {
  int w = 0, h = 0, used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &w, &h, &used) != 2 || size_t(used) != text.size())
    return false;
  if (w < 320 || h < 320 || w > 8192 || h > 8192) return false;
  width = w;
  height = h;
  return true;
}

// A folder under runs/ that holds no run yet: runs/NAME, runs/NAME-2, ...
std::string freeRunFolder(const std::string& name) {
  for (int k = 1;; ++k) {
    const std::string dir = "runs/" + name + (k == 1 ? "" : "-" + std::to_string(k));
    if (!fs::exists(dir + "/observables.jsonl") && !fs::exists(dir + "/checkpoint.bin")) return dir;
  }
}

std::unique_ptr<Run> openRun(GuiOptions& o) {
  if (fs::is_directory(o.source)) {
    if (!o.sets.empty())
      throw RunInputError(
          "--set changes a preset; a resumed run keeps its parameters (edit them "
          "in the window, or branch)");
    return Run::resume(o.source, o.force, o.threads);
  }
  Scene scene;
  try {
    scene = loadPreset(resolvePreset(o.source));  // a file, or a name as in shearlab run
    applyOverrides(scene, o.sets);
  } catch (const std::exception& e) {
    throw RunInputError(e.what());
  }
  RunStart start;
  start.folder = o.out.empty() ? freeRunFolder(fs::path(o.source).stem().string()) : o.out;
  start.force = o.force;
  start.threads = o.threads;
  return Run::create(scene, start);
}

int runGui(GuiOptions& o) {
  std::vector<ScriptStep> script;
  if (!o.script.empty()) script = parseGuiScript(o.script);
  if (const std::string why = windowUnavailableReason(); !why.empty()) {
    std::fprintf(stderr, "shearlab gui: %s\n", why.c_str());
    return kExitBadInput;
  }
  if (o.source.empty()) o.source = defaultPresetDir() + "/sliding.json";
  if (o.threads == 0) o.threads = std::max(1, omp_get_max_threads() - 1);  // one core draws
  std::unique_ptr<Run> run = openRun(o);
  std::fprintf(stderr, "shearlab gui: %s writes %s\n", o.source.c_str(), run->folder().c_str());
  if (!fs::is_directory(o.source)) {  // what the run will cost if left to the end
    const CostEstimate e =
        estimateCost(run->scene(), measureRateOneThread(run->scene(), 0.15), o.threads);
    std::fprintf(stderr, "shearlab gui: estimate to the end: %s\n", describeCost(e).c_str());
    constexpr double kLongRunSeconds = 60;  // as `shearlab run` names it for long runs only
    if (const auto route = fasterRoute(run->scene()); route && e.wallSeconds > kLongRunSeconds)
      for (const std::string& line : routeNotice(*route))
        std::fprintf(stderr, "shearlab gui: %s\n", line.c_str());
  }
  // Mesa's software rasterizer starts a thread per core; the engine's threads need them. The
  // window keeps to the core it draws on (unless LP_NUM_THREADS says otherwise).
  const int spare = std::max(0, omp_get_num_procs() - o.threads - 1);
  setenv("LP_NUM_THREADS", std::to_string(spare).c_str(), /*overwrite=*/0);
  GlfwWindow window(o.width, o.height, "shearlab — " + run->scene().name);
  EngineOptions engineOptions;
  engineOptions.threads = o.threads;
  EngineThread engine(std::move(run), o.paused || !script.empty(), engineOptions);
  int code = kExitOk;
  {
    Workbench bench(window, engine, o.presets.empty() ? defaultPresetDir() : o.presets);
    ScriptRunner runner(std::move(script), engine, bench);
    installStopHandlers();
    auto now = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
    FrameStats stats;
    while (!window.shouldClose() && stopSignal() == 0) {
      const double frameStart = now();
      bench.pollEvents();
      runner.tick(now());
      bench.frame();
      stats.add(now(), engine.status(), *engine.latest());
      // At most kMaxFramesPerSecond: a faster window only takes time from the engine.
      const double next = frameStart + 1.0 / kMaxFramesPerSecond;
      if (now() < next) std::this_thread::sleep_for(std::chrono::duration<double>(next - now()));
      if (!bench.lastScreenshotError().empty()) {
        std::fprintf(stderr, "shearlab gui: screenshot: %s\n", bench.lastScreenshotError().c_str());
        code = kExitFailure;
      }
    }
    if (!o.stats.empty()) stats.write(o.stats, window.description(), bench.viewRedraws());
    for (const std::string& r : runner.refusals()) {
      std::fprintf(stderr, "shearlab gui: %s\n", r.c_str());
      code = kExitFailure;
    }
  }
  EngineCommand save;
  save.kind = EngineCommand::Kind::Checkpoint;
  engine.send(save);  // whatever the window did stays resumable
  engine.quit();
  const EngineStatus st = engine.status();
  std::fprintf(stderr, "shearlab gui: %s at strain %.3f (resume: shearlab gui %s)\n",
               st.folder.c_str(), st.strain, st.folder.c_str());
  if (st.failure) std::fprintf(stderr, "shearlab gui: the run stopped: %s\n", st.failure->c_str());
  return code;
}

}  // namespace
}  // namespace shearlab

int main(int argc, char** argv) {
  using namespace shearlab;
  GuiOptions o;
  ArgParser parser("gui", "shearlab gui [PRESET | RUN_DIR] [--out DIR] [--script FILE] ...",
                   "the interactive workbench: watch, edit, rewind and branch a run");
  parser
      .positional("PRESET|RUN_DIR",
                  "a preset to run, a file or a name as in shearlab run (default "
                  "presets/sliding.json), or a run folder to continue",
                  &o.source, false)
      .option("--out", "DIR", "the run's folder (default runs/NAME, or the next free runs/NAME-K)",
              &o.out, "-o")
      .option("--script", "FILE",
              "run the commands of FILE, one per line (docs/workbench.md); starts paused",
              &o.script)
      .option("--presets", "DIR", "where the scenes panel looks for presets (default presets/)",
              &o.presets)
      .option("--threads", "N", "engine threads (default: the cores less one, for the window)",
              [&](const std::string& v) { o.threads = parseInteger("--threads", v, 1, 256); })
      .option(
          "--size", "WxH", "window size in pixels (default 1600x1000)",
          [&](const std::string& v) {
            if (!parseWindowSize(v, o.width, o.height))
              throw UsageError("--size must be WIDTHxHEIGHT, 320 to 8192 each, got '" + v + "'");
          })
      .option("--set", "KEY=VALUE", "override a preset field (repeatable), as in shearlab run",
              [&](const std::string& v) { o.sets.push_back(v); })
      .option("--stats", "FILE",
              "at exit, write the frame rate and the engine's rate while the window was open "
              "(JSON; bench/gui_frame_rate.sh)",
              &o.stats)
      .flag("--paused", "open paused (step, then resume from the run panel)", &o.paused)
      .flag("--force", "overwrite --out if it holds a run", &o.force)
      .epilog(
          "Without a display it exits with code 2: `shearlab run PRESET --frames` makes the "
          "same pictures headless (or run the window under xvfb-run).");
  const std::vector<std::string> args(argv + 1, argv + argc);
  return runParsed(parser, args, [&] {
    try {
      return runGui(o);
    } catch (const RunInputError& e) {
      std::fprintf(stderr, "shearlab gui: %s\n", e.what());
      return int(kExitBadInput);
    } catch (const WindowUnavailable& e) {
      std::fprintf(stderr, "shearlab gui: %s\n", e.what());
      return int(kExitBadInput);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "shearlab gui: %s\n", e.what());
      return int(kExitFailure);
    }
  });
}
