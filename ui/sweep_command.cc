#include "sweep_command.h"

#include <unistd.h>

#include <omp.h>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include "cli_args.h"
#include "engine/io/checkpoint.h"
#include "engine/io/preset.h"
#include "engine/run/estimate.h"
#include "engine/run/faster_route.h"
#include "engine/run/sweep_plan.h"
#include "engine/run/sweep_table.h"
#include "preset_lookup.h"
#include "progress.h"
#include "run_command.h"
#include "slurm_script.h"
#include "sweep_runner.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char kInputFile[] = "sweep.input.json";

struct SweepOptions {
  std::string sweepFile, out, collect;
  int jobs = 0, threads = 0, chain = -1;
  bool retryFailed = false, quiet = false, estimateOnly = false, force = false;
  bool slurm = false, submit = false;
  SlurmOptions slurmOptions;
};

struct BadSweep : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("shearlab") : p.string();
}

SweepPlan loadPlan(const std::string& file) {
  try {
    return loadSweep(file, [](const std::string& p) { return resolvePreset(p); });
  } catch (const std::exception& e) {
    throw BadSweep(e.what());
  }
}

// DIR/sweep.input.json: the sweep file with its preset made absolute, so that --collect, a
// rerun and every Slurm task read the same plan. A folder holding another sweep is refused.
std::string adoptFolder(const SweepPlan& plan, const std::string& dir, bool force) {
  json input = json::parse(std::ifstream(plan.file));
  input["preset"] = plan.presetFile;
  const std::string file = (fs::path(dir) / kInputFile).string();
  if (fs::exists(file) && !force) {
    json before;
    try {
      before = json::parse(std::ifstream(file));
    } catch (const json::parse_error&) {
    }
    if (before != input)
      throw BadSweep("folder " + dir + " holds another sweep (" + file +
                     " differs): choose another --out, or --force to adopt it");
    return file;
  }
  fs::create_directories(dir);
  // Several processes may adopt one folder at once (Slurm tasks): each renames its own whole
  // copy into place.
  const std::string tmp = file + ".tmp." + std::to_string(::getpid());
  std::ofstream(tmp) << input.dump(2) << "\n";
  fs::rename(tmp, file);
  return file;
}

// A point folder started from other settings must not be mixed into this table.
void checkPointRecords(const SweepPlan& plan, const std::string& dir) {
  for (const SweepPoint& p : plan.points) {
    const fs::path f = fs::path(pointFolder(dir, p)) / "sweep_point.json";
    if (!fs::exists(f)) continue;
    const json was = json::parse(std::ifstream(f)), now = pointRecord(plan, p);
    if (was.value("preset", json()) != now["preset"] || was.value("set", json()) != now["set"])
      throw BadSweep("point folder " + pointFolder(dir, p) +
                     " was started with other settings than this sweep gives it (see its "
                     "sweep_point.json): remove it or choose another --out");
  }
}

// One calibration per class of step among the points: a sweep that mixes integrators or
// friction (or holds implicit points) must not price every point at its first point's rate.
std::vector<double> pointSeconds(const SweepPlan& plan) {
  std::map<std::string, double> rates;
  std::vector<double> s;
  for (const SweepPoint& p : plan.points) {
    const std::string key = rateClass(p.scene);
    auto it = rates.find(key);
    if (it == rates.end()) it = rates.emplace(key, measureRateOneThread(p.scene)).first;
    s.push_back(estimateCost(p.scene, it->second, 1).wallSeconds);
  }
  return s;
}

void printEstimate(const SweepPlan& plan, const std::vector<double>& seconds, int jobs) {
  double total = 0, steps = 0;
  for (size_t i = 0; i < seconds.size(); ++i) {
    total += seconds[i];
    const CostEstimate e = estimateCost(plan.points[i].scene, 1, 1);
    steps += double(e.prepSteps + e.shearSteps) * e.grains;
  }
  std::fprintf(stderr,
               "shearlab sweep: %zu points in %zu chains, %.3g particle-steps: about %s of runs on "
               "one thread, %s on %d job%s here\n",
               plan.points.size(), plan.chains.size(), steps, formatDuration(total).c_str(),
               formatDuration(total / std::max(1, jobs)).c_str(), jobs, jobs == 1 ? "" : "s");
  // Named, not priced: each implicit point would take a calibration of its own.
  size_t routed = 0;
  std::optional<FasterRoute> route;
  for (const SweepPoint& p : plan.points)
    if (auto r = fasterRoute(p.scene)) ++routed, route = std::move(r);
  if (!route) return;
  const json resolved = sceneToJson(route->scene);
  json fields = json::object();  // the route's fields as a sweep's "set" takes them
  for (const std::string& a : route->assignments) {
    const std::string key = a.substr(0, a.find('='));
    fields[key] = resolved.at(key);
  }
  std::fprintf(stderr,
               "shearlab sweep: %zu of the %zu points (a fixed explicit step between walls at "
               "J <= 1e-3) have a faster route, %s on those points: 5-11x less wall time "
               "at J = 1e-3 to 1e-4 in the accuracy map (docs/accuracy.md \"How long a point at "
               "J = 1e-4 takes\"; `shearlab estimate` prices a point)\n",
               routed, plan.points.size(), fields.dump().c_str());
}

void printTable(const json& rows) {
  std::printf("%-28s %-8s %-6s %10s %10s %10s %10s\n", "point", "status", "steady", "mu", "phi",
              "J", "D_c/D_v");
  for (const json& r : rows) {
    auto num = [&](const char* k) { return r[k].is_number() ? r[k].get<double>() : std::nan(""); };
    std::printf("%-28s %-8s %-6s %10.4g %10.4g %10.4g %10.4g\n",
                r["point"].get<std::string>().c_str(), r["status"].get<std::string>().c_str(),
                r["steady"].is_boolean() ? (r["steady"].get<bool>() ? "yes" : "no") : "-",
                num("mu"), num("phi"), num("J"), num("cont_visc_ratio"));
  }
}

int collect(const std::string& dir) {
  const std::string input = (fs::path(dir) / kInputFile).string();
  if (!fs::exists(input))
    throw BadSweep("no sweep in " + dir + " (no " + kInputFile + "): give a sweep's --out folder");
  const SweepPlan plan = loadPlan(input);
  const json rows = writeSweepTable(plan, dir);
  printTable(rows);
  std::printf("shearlab sweep: table in %s/sweep.csv and sweep.json\n", dir.c_str());
  return kExitOk;
}

int submitOrWriteSlurm(const SweepPlan& plan, const SweepOptions& o, const std::string& dir,
                       const std::string& input) {
  const fs::path scriptDir = fs::path(dir) / "slurm";
  fs::create_directories(scriptDir);
  const std::string script = (scriptDir / "sweep.sbatch").string();
  writeFileAtomically(script, slurmArrayScript(plan, o.slurmOptions, selfExecutable(), input, dir));
  std::printf("shearlab sweep: job array script %s (%zu tasks)\n", script.c_str(),
              plan.chains.size());
  if (!o.submit) {
    std::printf("submit it with: sbatch %s\nthen gather: shearlab sweep --collect %s\n",
                script.c_str(), dir.c_str());
    return kExitOk;
  }
  const std::string cmd = "sbatch --parsable '" + script + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) throw std::runtime_error("cannot run sbatch");
  std::string outText;
  char buf[256];
  while (fgets(buf, sizeof buf, pipe.get())) outText += buf;
  const int status = pclose(pipe.release());
  while (!outText.empty() && (outText.back() == '\n' || outText.back() == '\r')) outText.pop_back();
  if (status != 0) {
    std::fprintf(stderr, "shearlab sweep: sbatch failed: %s\n", outText.c_str());
    return kExitFailure;
  }
  writeFileAtomically((scriptDir / "job_id").string(), outText + "\n");
  std::printf("shearlab sweep: submitted job %s; when it is done: shearlab sweep --collect %s\n",
              outText.c_str(), dir.c_str());
  return kExitOk;
}

int runSweep(SweepOptions o) {
  if (!o.collect.empty()) return collect(fs::absolute(o.collect).lexically_normal().string());
  try {
    o.sweepFile = resolvePreset(o.sweepFile);  // a name: presets/NAME.json, or installed
  } catch (const PresetNotFound& e) {
    throw BadSweep(e.what());
  }
  const SweepPlan plan = loadPlan(o.sweepFile);
  if (o.out.empty()) o.out = "runs/" + fs::path(o.sweepFile).stem().string();
  const std::string dir = fs::absolute(o.out).lexically_normal().string();
  if (o.chain >= int(plan.chains.size()))
    throw UsageError("--chain " + std::to_string(o.chain) + ": the sweep has " +
                     std::to_string(plan.chains.size()) + " chains (0 to " +
                     std::to_string(plan.chains.size() - 1) + ")");
  const int cores = std::max(1, omp_get_num_procs());
  if (o.jobs == 0) o.jobs = std::max(1, std::min<int>(cores, int(plan.chains.size())));
  if (o.threads == 0 && o.jobs > 1) o.threads = 1;
  const std::string input = o.estimateOnly ? "" : adoptFolder(plan, dir, o.force);
  if (!o.estimateOnly) checkPointRecords(plan, dir);

  std::vector<double> seconds;
  if (o.chain < 0 && !o.slurm) {
    seconds = pointSeconds(plan);
    printEstimate(plan, seconds, o.jobs);
  }
  if (o.estimateOnly) return kExitOk;
  if (o.slurm) return submitOrWriteSlurm(plan, o, dir, input);

  SweepRunOptions run;
  run.dir = dir;
  run.executable = selfExecutable();
  run.jobs = o.chain >= 0 ? 1 : o.jobs;
  run.threads = o.threads;
  run.retryFailed = o.retryFailed;
  run.quiet = o.quiet;
  run.pointSeconds = seconds;
  if (o.chain >= 0) run.chains = {o.chain};
  const SweepOutcome r = runSweepHere(plan, run);
  if (r.stopSignal) {
    std::fprintf(stderr,
                 "shearlab sweep: stopped by signal %d; running points checkpointed. Continue "
                 "with the same command.\n",
                 r.stopSignal);
    return kExitInterrupted + (r.stopSignal == SIGTERM ? 13 : 0);
  }
  if (o.chain < 0) {
    printTable(writeSweepTable(plan, dir));
    std::printf("shearlab sweep: %d done, %d failed; table in %s/sweep.csv\n", r.done, r.failed,
                dir.c_str());
  }
  if (r.failed > 0) {
    for (const json& row : sweepRows(plan, dir))
      if (row["status"] == "failed")
        std::fprintf(
            stderr, "shearlab sweep: point %s failed: %s\n",
            row["point"].get<std::string>().c_str(),
            row["diagnosis"].is_string() ? row["diagnosis"].get<std::string>().c_str() : "");
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int sweepCommand(const std::vector<std::string>& args) {
  SweepOptions o;
  ArgParser p("sweep",
              "shearlab sweep SWEEP.json [--out DIR] [--jobs N] [--threads N] [--retry-failed]\n"
              "       shearlab sweep SWEEP.json --slurm [--partition P] [--time T] "
              "[--cpus-per-task N] [--submit]\n"
              "       shearlab sweep SWEEP.json --chain K --out DIR   (one chain: a Slurm task)\n"
              "       shearlab sweep SWEEP.json --estimate\n"
              "       shearlab sweep --collect DIR",
              "Runs every point of a sweep file, each an ordinary run in DIR/points/NAME, and "
              "gathers\nDIR/sweep.csv and DIR/sweep.json. Rerun the same command to resume.");
  p.positional("SWEEP.json", "the sweep file (presets/sweep-quick.json)", &o.sweepFile, false)
      .option("--out", "DIR", "the sweep's folder (default runs/NAME of the sweep file)", &o.out,
              "-o")
      .option(
          "--jobs", "N", "points at a time here (default: one per core, at most the chains)",
          [&o](const std::string& v) { o.jobs = parseInteger("--jobs", v, 1, 1024); }, "-j")
      .option("--threads", "N", "threads of each point's run (default 1 when --jobs > 1)",
              [&o](const std::string& v) { o.threads = parseInteger("--threads", v, 1, 1024); })
      .flag("--retry-failed", "run the failed points again (they are skipped otherwise)",
            &o.retryFailed)
      .flag("--estimate", "print the plan's cost and run nothing", &o.estimateOnly)
      .flag("--force", "adopt a folder that holds another sweep file", &o.force)
      .flag("--quiet", "no progress lines", &o.quiet, "-q")
      .option("--chain", "K", "run only chain K (what each Slurm array task does)",
              [&o](const std::string& v) { o.chain = parseInteger("--chain", v, 0, 1 << 30); })
      .option("--collect", "DIR", "gather DIR/sweep.csv from the point folders, whatever ran them",
              &o.collect)
      .flag("--slurm", "write DIR/slurm/sweep.sbatch, a job array with one task per chain",
            &o.slurm)
      .option("--partition", "P", "with --slurm: the partition", &o.slurmOptions.partition)
      .option("--time", "T", "with --slurm: each task's time limit (e.g. 4:00:00)",
              &o.slurmOptions.time)
      .option("--cpus-per-task", "N", "with --slurm: threads of each task's runs (default 1)",
              [&o](const std::string& v) {
                o.slurmOptions.cpusPerTask = parseInteger("--cpus-per-task", v, 1, 1024);
              })
      .flag("--submit", "with --slurm: submit the script with sbatch", &o.submit)
      .check([&o] {
        if (o.collect.empty() == o.sweepFile.empty())
          throw UsageError(o.collect.empty() ? "missing SWEEP.json"
                                             : "give either SWEEP.json or --collect DIR");
        if (!o.slurm &&
            (o.submit || !o.slurmOptions.partition.empty() || !o.slurmOptions.time.empty()))
          throw UsageError("--submit, --partition and --time need --slurm");
        if (o.slurm && o.chain >= 0)
          throw UsageError("--chain is what a Slurm task runs: not with --slurm");
      })
      .epilog(
          "A sweep file: {\"preset\": \"demo\", \"set\": {\"N\": 400},\n"
          "  \"grid\": {\"mu_p\": [0, 1], \"J\": [0.1, 0.01]}, \"points\": [...], \"warm_start\": "
          "true}\n"
          "Points differing only in J form a chain, run from the largest J down, each\n"
          "warm-started from the previous point's final state. Interrupt with Ctrl-C: running\n"
          "points checkpoint; the same command resumes. A failed point is reported with its\n"
          "diagnosis and does not stop the others (exit 1 at the end).\n");
  return runParsed(p, args, [&] {
    try {
      return runSweep(std::move(o));
    } catch (const UsageError& e) {
      std::fprintf(stderr, "shearlab sweep: %s\n", e.what());
      return int(kExitBadInput);
    } catch (const BadSweep& e) {
      std::fprintf(stderr, "shearlab sweep: %s\n", e.what());
      return int(kExitBadInput);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "shearlab sweep: error: %s\n", e.what());
      return int(kExitFailure);
    }
  });
}

}  // namespace shearlab
