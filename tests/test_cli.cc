// End-to-end runs of the `shearlab` binary: the files a run writes, their names and shapes;
// bad input refused before any work; interruption by SIGINT / SIGTERM and resumption to a
// result identical to an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_support.h"
#include "engine/io/observable_log.h"
#include "engine/io/xyz.h"
#include "sanitizer_build.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using cli::firstDifference;
using cli::kBinary;
using cli::Output;
using cli::Result;
using cli::run;
using cli::runCapturing;
using cli::slurp;
using nlohmann::json;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("shearlab_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string writePreset(const std::string& name, const std::string& content) {
  const std::string path = scratch(name);
  std::ofstream(path) << content;
  return path;
}

// A tiny scene that runs in a second or two.
const char kTiny[] = R"({"description": "tiny test scene", "N": 120, "mu_p": 0.5, "J": 0.05,
  "strain": 0.6, "preparation": "direct", "sample_every": 0.05, "transient_block": 0.2,
  "error_block": 0.1, "bulk_margin": 1.0, "seed": 5})";

TEST(Cli, RunWritesLogSummaryAndFinalState) {
  const std::string preset = writePreset("tiny.json", kTiny), out = scratch("run1");
  fs::remove_all(out);
  const Result r = run({"run", preset, "--out", out, "--threads", "1"});
  ASSERT_EQ(r.code, 0) << r.err;

  // Log: a header, then one valid JSON object per sample with the physics.md names.
  const LogContents log = readObservableLog(out + "/observables.jsonl");
  EXPECT_EQ(log.header.at("scene"), "tiny");
  EXPECT_EQ(log.header.at("parameters").at("N"), 120);
  for (const char* key : {"version", "scene_hash", "units", "observables"})
    EXPECT_TRUE(log.header.contains(key)) << key;
  for (const char* key : {"N", "mu_p", "J", "Delta", "strain", "seed"})
    EXPECT_TRUE(log.header.at("parameters").contains(key)) << key;
  EXPECT_EQ(log.samples.size(), 12u);  // 0.6 strain / 0.05
  std::ifstream lines(out + "/observables.jsonl");
  std::string line;
  std::getline(lines, line);
  std::getline(lines, line);
  const json first = json::parse(line);
  for (const char* key : {"mu", "phi", "J", "L", "L_T", "L_R", "chi", "z", "P_ext", "D_visc",
                          "D_slid", "D_roll", "energy_residual", "overlap_max", "strain"})
    EXPECT_TRUE(first.contains(key)) << key;

  // Summary: {"mean", "error"} per observable, the residual and the cost.
  const json summary = json::parse(slurp(out + "/summary.json"));
  for (const char* key :
       {"mu", "phi", "J", "L", "L_T", "L_R", "chi", "z", "P_ext", "D_visc", "D_slid", "D_roll"}) {
    ASSERT_TRUE(summary.contains(key)) << key;
    EXPECT_TRUE(summary[key].contains("mean")) << key;
    EXPECT_TRUE(summary[key].contains("error")) << key;
  }
  EXPECT_TRUE(summary.at("energy_residual").is_number());
  EXPECT_GT(summary.at("particle_steps_per_s").get<double>(), 0.0);
  EXPECT_GT(summary.at("cost").at("wall_seconds").get<double>(), 0.0);
  EXPECT_EQ(summary.at("scene_hash"), log.header.at("scene_hash"));

  // Final state: every grain, readable back, with its contacts beside it.
  Snapshot s = readExtendedXyz(out + "/final.xyz");
  EXPECT_EQ(s.size(), log.header.at("derived").at("grains").get<size_t>());
  size_t free = 0;
  for (uint8_t k : s.kind) free += k == 0;
  EXPECT_EQ(free, 120u);
  readContacts(contactsPathFor(out + "/final.xyz"), s);
  EXPECT_GT(s.contacts.size(), 50u);
  EXPECT_TRUE(fs::exists(out + "/checkpoint.bin"));
}

TEST(Cli, BadPresetIsRefusedBeforeAnyWork) {
  const std::string preset = writePreset("bad.json", R"({"N": 120, "mu_p": -0.5})");
  const std::string out = scratch("bad_out");
  fs::remove_all(out);
  const Result r = run({"run", preset, "--out", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("field 'mu_p' must be a number in [0, 100], got -0.5"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing should be written";
  EXPECT_EQ(run({"run", scratch("missing.json")}).code, 2);
  EXPECT_EQ(run({"run", preset, "--bogus"}).code, 2);
  EXPECT_EQ(run({"frobnicate"}).code, 2);
}

TEST(Cli, RefusesToOverwriteARunWithoutForce) {
  const std::string preset = writePreset("tiny2.json", kTiny), out = scratch("run_twice");
  fs::remove_all(out);
  ASSERT_EQ(run({"run", preset, "--out", out, "--set", "strain=0.1"}).code, 0);
  const Result again = run({"run", preset, "--out", out});
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("already holds a run"), std::string::npos) << again.err;
  EXPECT_EQ(run({"run", preset, "--out", out, "--force", "--set", "strain=0.1"}).code, 0);
}

TEST(Cli, ResumeOfAMissingFolderWritesNothing) {
  const std::string missing = scratch("no_such_run");
  fs::remove_all(missing);
  const Result r = run({"run", "--resume", missing});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a folder holding a run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(missing));
}

TEST(Cli, RefusesScenesThatDoNotFitInMemory) {
  // Under an address-space limit of 1 GB, 5 million disks (about 4 GB) must be refused before
  // anything is allocated, whatever the machine has.
#if defined(SHEARLAB_UNDER_ASAN)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of shadow address space, so no binary "
                  "built with it starts under ulimit -v; the Release suite runs this test";
#endif
  const std::string preset = writePreset("huge.json", R"({"N": 5000000})");
  const std::string err = scratch("huge_err.txt");
  const std::string cmd = "bash -c \"ulimit -v 1000000 && '" + kBinary + "' run '" + preset +
                          "' --out '" + scratch("huge_out") + "'\" > /dev/null 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(slurp(err).find("would need about"), std::string::npos) << slurp(err);
  EXPECT_FALSE(fs::exists(scratch("huge_out")));
}

void interruptAndResume(int signal, int expectedCode) {
  const std::string preset = writePreset("longer.json", kTiny);
  const std::string ref = scratch("ref_" + std::to_string(signal)),
                    cut = scratch("cut_" + std::to_string(signal));
  fs::remove_all(ref);
  fs::remove_all(cut);
  const std::vector<std::string> extra = {"--threads", "1", "--set", "strain=3"};
  std::vector<std::string> a = {"run", preset, "--out", ref};
  a.insert(a.end(), extra.begin(), extra.end());
  ASSERT_EQ(run(a).code, 0);

  std::vector<std::string> b = {"run", preset, "--out", cut};
  b.insert(b.end(), extra.begin(), extra.end());
  const pid_t pid = cli::start(b, scratch("cut_err.txt"));
  // Wait until some samples are logged, then interrupt mid-run.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (cli::lineCount(cut + "/observables.jsonl") < 10 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, signal);
  EXPECT_EQ(cli::wait(pid), expectedCode) << slurp(scratch("cut_err.txt"));  // -signal if killed
  EXPECT_NE(slurp(scratch("cut_err.txt")).find("--resume"), std::string::npos);
  ASSERT_TRUE(fs::exists(cut + "/checkpoint.bin"));
  // Every line of the interrupted log is valid JSON.
  EXPECT_NO_THROW(readObservableLog(cut + "/observables.jsonl"));
  const size_t linesAtStop = cli::lineCount(cut + "/observables.jsonl");
  EXPECT_LT(linesAtStop, cli::lineCount(ref + "/observables.jsonl")) << "stopped too late to test";

  const Result resumed = run({"run", "--resume", cut, "--threads", "2"});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(firstDifference(cut + "/observables.jsonl", ref + "/observables.jsonl"), "");
  EXPECT_EQ(firstDifference(cut + "/final.xyz", ref + "/final.xyz"), "");
  json a1 = json::parse(slurp(ref + "/summary.json")),
       b1 = json::parse(slurp(cut + "/summary.json"));
  a1.erase("cost"), b1.erase("cost"), a1.erase("particle_steps_per_s"),
      b1.erase("particle_steps_per_s");
  EXPECT_TRUE(a1 == b1) << "summaries differ beyond their cost";
}

TEST(Cli, SigintCheckpointsAndResumeIsBitIdentical) {
  interruptAndResume(SIGINT, 130);
}
TEST(Cli, SigtermCheckpointsAndResumeIsBitIdentical) {
  interruptAndResume(SIGTERM, 143);
}

TEST(Cli, EverySubcommandAnswersHelpOnStdoutWithExitZero) {
  // Every one, also where a part is not built (plot without the renderer, gui without GLFW),
  // and gui without a display: the man page is made from these.
  const std::vector<std::string> commands = {"run",    "estimate", "analyse", "replay",
                                             "render", "gui",      "plot",    "figures",
                                             "sweep",  "schema",   "version"};
  std::string display;
  if (const char* d = std::getenv("DISPLAY")) display = d;
  unsetenv("DISPLAY");
  for (const std::string& command : commands) {
    for (const std::string flag : {"--help", "-h"}) {
      const Output o = runCapturing({command, flag});
      EXPECT_EQ(o.code, 0) << command << " " << flag << ": " << o.err;
      EXPECT_EQ(o.out.rfind("usage: shearlab " + command, 0), 0u) << command << "\n" << o.out;
      EXPECT_NE(o.out.find("-h, --help"), std::string::npos) << command;
      EXPECT_EQ(o.err, "") << command;
    }
    // Help wins over anything else on the line; `shearlab help CMD` is the same text.
    const Output late = runCapturing({command, "--bogus", "--help"});
    EXPECT_EQ(late.code, 0) << command;
    EXPECT_EQ(runCapturing({"help", command}).out, runCapturing({command, "--help"}).out);
  }
  if (!display.empty()) setenv("DISPLAY", display.c_str(), 1);
  // Each subcommand's help lists all of its options.
  const std::string run = runCapturing({"run", "--help"}).out;
  for (const char* option :
       {"--out", "--set", "--resume", "--from", "--threads", "--force", "--quiet", "--dump-every",
        "--dump-contacts", "--frames", "--frames-every", "--size", "--color"})
    EXPECT_NE(run.find(option), std::string::npos) << option;
  const std::string render = runCapturing({"render", "--help"}).out;
  for (const char* option :
       {"--out", "--color", "--size", "--arrows", "--range", "--contacts", "nonaffine"})
    EXPECT_NE(render.find(option), std::string::npos) << option;
  const Output top = runCapturing({"--help"});
  EXPECT_EQ(top.code, 0);
  for (const char* command : {"run", "render", "schema", "analyse", "--dump-every", "--contacts"})
    EXPECT_NE(top.out.find(command), std::string::npos) << command;
}

TEST(Cli, UsageErrorsExitTwoAndNameTheOption) {
  const std::string preset = writePreset("tiny_usage.json", kTiny);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"run", preset, "--bogus"}, "unknown option --bogus"},
      {{"run", preset, "--out"}, "--out needs a value"},
      {{"run", preset, "--threads", "many"}, "--threads must be"},
      {{"run", preset, "--frames-every", "-1", "--frames"}, "--frames-every must be"},
      {{"run", preset, "--size", "9x9", "--frames"}, "--size must be"},
      {{"run", preset, "--force=yes"}, "--force takes no value"},
      {{"run"}, "missing PRESET"},
      {{"run", preset, "--resume", scratch("somewhere")}, "give either PRESET or --resume"},
      {{"render", "--frobnicate"}, "unknown option --frobnicate"},
      {{"render", "state.xyz"}, "missing --out"},
      {{"render", "state.xyz", "--out", "x.png", "--range", "0"}, "--range must be"},
      {{"schema", "--bogus"}, "unknown option --bogus"},
      {{"schema", "extra"}, "unexpected argument extra"},
      {{"analyse"}, "missing RUN_DIR"},
      {{"analyse", "dir", "--bogus"}, "unknown option --bogus"},
      {{"version", "--bogus"}, "unknown option --bogus"},
      {{"version", "extra"}, "unexpected argument extra"},
      {{"frobnicate"}, "unknown command 'frobnicate'"},
  };
  for (const auto& c : cases) {
    const Output o = runCapturing(c.args);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    EXPECT_EQ(o.code, 2) << line << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << line << "\n" << o.err;
  }
  EXPECT_FALSE(fs::exists("runs/tiny_usage")) << "a usage error runs nothing";
}

TEST(Cli, VersionIsPrinted) {
  for (const std::string flag : {"--version", "version"}) {
    const Output o = runCapturing({flag});
    EXPECT_EQ(o.code, 0);
    EXPECT_EQ(o.out.rfind("shearlab ", 0), 0u) << o.out;
    EXPECT_GT(o.out.size(), std::string("shearlab \n").size());
  }
}

// With stderr in a file (a batch job), the first progress line comes as the shear starts and
// the rate is measured from there: never "93% ... ETA ? ... 0.00e+00 particle-steps/s".
TEST(Cli, ProgressToAFileStartsWithTheShearAndMeasuresTheRate) {
  const std::string preset = writePreset("tiny_progress.json", kTiny), out = scratch("progress");
  fs::remove_all(out);
  const Result r = run({"run", preset, "--out", out, "--threads", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> lines;
  std::istringstream in(r.err);
  for (std::string line; std::getline(in, line);)
    if (line.find("%  strain ") != std::string::npos) lines.push_back(line);
  ASSERT_GE(lines.size(), 2u) << r.err;
  EXPECT_EQ(lines.front().rfind("shearlab: 0%  strain 0/", 0), 0u) << lines.front();
  for (const auto& line : lines) {
    EXPECT_EQ(line.find("0.00e+00"), std::string::npos) << line;
    EXPECT_EQ(line.find('\r'), std::string::npos) << "no terminal bar in a file: " << line;
  }
  const std::string& last = lines.back();
  EXPECT_EQ(last.rfind("shearlab: 100%  strain 0.6", 0), 0u) << last;
  const size_t unit = last.find(" particle-steps/s");
  ASSERT_NE(unit, std::string::npos) << last;
  const double rate = std::stod(last.substr(last.rfind(' ', unit - 1) + 1));
  EXPECT_GT(rate, 1e4) << last;
}

TEST(Cli, ResumeRefusesAFolderOfAnotherScene) {
  const std::string preset = writePreset("tiny3.json", kTiny), out = scratch("mismatch");
  fs::remove_all(out);
  ASSERT_EQ(run({"run", preset, "--out", out, "--set", "strain=0.1"}).code, 0);
  // Replace the log header's scene hash as if the folder held another scene.
  std::string log = slurp(out + "/observables.jsonl");
  const json header = json::parse(log.substr(0, log.find('\n')));
  const std::string hash = header.at("scene_hash");
  log.replace(log.find(hash), hash.size(), std::string(hash.size(), '0'));
  std::ofstream(out + "/observables.jsonl") << log;
  const Result r = run({"run", "--resume", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("belongs to scene"), std::string::npos) << r.err;
  // A corrupt checkpoint is detected by its checksum.
  std::string ck = slurp(out + "/checkpoint.bin");
  ck[ck.size() / 2] ^= 0x5a;
  std::ofstream(out + "/checkpoint.bin", std::ios::binary) << ck;
  const Result c = run({"run", "--resume", out, "--force"});
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("checksum"), std::string::npos) << c.err;
}

}  // namespace
}  // namespace shearlab
