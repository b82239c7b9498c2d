// Faults, end to end through the binary: kill -9 mid-run, a crash while a checkpoint is being
// written, a disk that fills up mid-run, output folders that cannot be written, and resume
// folders that must be refused (another version, a damaged checkpoint). In every case at most
// the samples since the last checkpoint are lost, and a resumed run equals an uninterrupted one.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>

#include "cli_support.h"
#include "engine/io/checkpoint.h"
#include "engine/io/observable_log.h"
#include "engine/io/preset.h"
#include "engine/physics/rng.h"
#include "engine/version.h"
#include "test_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ~3 s on one thread (Delta = 1e-4 makes the steps), so a 1 s checkpoint lands mid-run.
const char kScene[] = R"({"description": "fault test scene", "N": 120, "mu_p": 0.5,
  "J": 0.05, "Delta": 1e-4, "strain": 10, "preparation": "direct", "sample_every": 0.05,
  "transient_block": 0.2, "error_block": 0.1, "bulk_margin": 1.0, "seed": 5,
  "checkpoint_seconds": 1})";

std::vector<std::string> runArgs(const std::string& preset, const std::string& out) {
  return {"run", preset, "--out", out, "--threads", "1", "--quiet"};
}

void expectSameResult(const std::string& ref, const std::string& other) {
  EXPECT_EQ(cli::firstDifference(ref + "/observables.jsonl", other + "/observables.jsonl"), "");
  EXPECT_EQ(cli::firstDifference(ref + "/final.xyz", other + "/final.xyz"), "");
  json a = json::parse(cli::slurp(ref + "/summary.json"));
  json b = json::parse(cli::slurp(other + "/summary.json"));
  for (json* s : {&a, &b}) s->erase("cost"), s->erase("particle_steps_per_s");
  EXPECT_TRUE(a == b) << "summaries differ beyond their cost";
}

// Samples (lines after the header) in the first `bytes` bytes of a log.
size_t samplesWithin(const std::string& log, int64_t bytes) {
  const std::string text = cli::slurp(log).substr(0, static_cast<size_t>(bytes));
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
}

// Every line of the log is a complete JSON line: readable, and nothing after the last '\n'.
void expectValidLineByLine(const std::string& log) {
  EXPECT_NO_THROW(readObservableLog(log));
  const std::string text = cli::slurp(log);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "a torn last line in " << log;
}

TEST(Faults, KillDashNineLosesAtMostTheSamplesSinceTheLastCheckpoint) {
  const std::string dir = cli::scratchDir("kill9"), preset = dir + "/scene.json";
  cli::writeFile(preset, kScene);
  const std::string ref = dir + "/ref", cut = dir + "/cut";
  const pid_t refPid = cli::start(runArgs(preset, ref), dir + "/ref.err");
  const pid_t cutPid = cli::start(runArgs(preset, cut), dir + "/cut.err");

  // Wait for a checkpoint, then for a few samples beyond it, then kill without warning.
  const std::string ckPath = cut + "/checkpoint.bin", log = cut + "/observables.jsonl";
  ASSERT_TRUE(cli::waitFor([&] { return fs::exists(ckPath); }, 120)) << "no checkpoint";
  const int64_t covered = readCheckpoint(ckPath).header.logBytes;
  ASSERT_TRUE(
      cli::waitFor([&] { return cli::lineCount(log) > samplesWithin(log, covered) + 4; }, 60));
  kill(cutPid, SIGKILL);
  ASSERT_EQ(cli::wait(cutPid), -SIGKILL) << "the run ended before the kill: make it longer\n"
                                         << cli::slurp(dir + "/cut.err");

  // The log is valid line by line and never behind the checkpoint; the checkpoint is whole.
  expectValidLineByLine(log);
  const CheckpointFile last = readCheckpoint(ckPath);
  const size_t logged = cli::lineCount(log) - 1, kept = samplesWithin(log, last.header.logBytes);
  EXPECT_GE(logged, kept);
  std::printf("kill -9: %zu samples logged, %zu covered by the last checkpoint, %zu to redo\n",
              logged, kept, logged - kept);

  // A crash in the middle of the next checkpoint would have left a partial temporary file.
  const std::string whole = cli::slurp(ckPath);
  cli::writeFile(ckPath + ".tmp", whole.substr(0, whole.size() / 3));

  const cli::Result resumed = cli::run({"run", "--resume", cut, "--threads", "1", "--quiet"});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  ASSERT_EQ(cli::wait(refPid), 0) << cli::slurp(dir + "/ref.err");
  expectSameResult(ref, cut);
  EXPECT_FALSE(fs::exists(ckPath + ".tmp")) << "the leftover is replaced at the next checkpoint";
}

TEST(Faults, CrashWhileWritingACheckpointLeavesTheLastOneWhole) {
  // A child writes checkpoints of two states in a loop; it is killed at random moments. The
  // file must always read back whole as one of the two (write, fsync, rename).
  const std::string dir = cli::scratchDir("atomic"), path = dir + "/checkpoint.bin";
  Simulation a(testing::quickScene(60, 0.5, 0.05, 0.5)), b(testing::quickScene(60, 0.5, 0.05, 0.5));
  b.finishPreparation();
  b.advance(200);
  const CheckpointHeader ha{kVersion, "a", "{}", 111, 0}, hb{kVersion, "b", "{}", 222, 0};
  writeCheckpoint(path, ha, a);
  Rng rng(11);
  int crashes = 0, midWrite = 0;
  for (; crashes < 40; ++crashes) {
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
      for (uint64_t k = 0;; ++k) {
        try {
          writeCheckpoint(path, k % 2 ? hb : ha, k % 2 ? b : a);
        } catch (...) {
          _exit(3);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200 + rng.below(5000)));
    kill(pid, SIGKILL);
    ASSERT_EQ(cli::wait(pid), -SIGKILL) << "the writer failed on its own";
    midWrite += fs::exists(path + ".tmp");
    CheckpointFile f;
    ASSERT_NO_THROW(f = readCheckpoint(path)) << "after crash " << crashes;
    EXPECT_TRUE(f.header.logBytes == 111 || f.header.logBytes == 222);
    EXPECT_EQ(f.header.sceneHash, f.header.logBytes == 111 ? "a" : "b") << "header and body agree";
  }
  std::printf("atomic checkpoints: %d crashes, %d of them left a partial .tmp (ignored)\n", crashes,
              midWrite);
}

// ---- disks: full, read-only, in the way ---------------------------------------------------

// A small tmpfs mounted for one test (root only), unmounted at the end.
class Tmpfs {
 public:
  Tmpfs(const std::string& dir, const std::string& options, unsigned long flags = 0) : dir_(dir) {
    fs::create_directories(dir);
    if (::mount("shearlab-test", dir.c_str(), "tmpfs", flags, options.c_str()) == 0)
      mounted_ = true;
    else
      error_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_, error_;
  bool mounted_ = false;
};

// Fills the file system holding `path` to the last byte.
void fillUp(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  const std::vector<char> chunk(1 << 16, 'x');
  for (size_t n = chunk.size(); n > 0; n /= 2)
    while (::write(fd, chunk.data(), n) == static_cast<ssize_t>(n)) {
    }
  ::close(fd);
}

#define SKIP_WITHOUT_TMPFS(mount)                                                       \
  if (::getuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs: not tested"; \
  if (!(mount).mounted())                                                               \
  GTEST_SKIP() << "cannot mount a tmpfs (" << (mount).error() << "): not tested"

// Runs the fault scene onto a 4 MB tmpfs and fills it once the first checkpoint is written.
struct FullDiskRun {
  std::string dir, ref, cut, err;
  int code = 0;
  pid_t refPid = 0;
};

void runUntilTheDiskIsFull(FullDiskRun& f) {
  const std::string preset = f.dir + "/scene.json";
  cli::writeFile(preset, kScene);
  f.ref = f.dir + "/ref";
  f.cut = f.dir + "/disk/cut";
  f.refPid = cli::start(runArgs(preset, f.ref), f.dir + "/ref.err");
  const pid_t cutPid = cli::start(runArgs(preset, f.cut), f.dir + "/cut.err");
  ASSERT_TRUE(cli::waitFor([&] { return fs::exists(f.cut + "/checkpoint.bin"); }, 120));
  fillUp(f.dir + "/disk/filler");
  f.code = cli::wait(cutPid);
  f.err = cli::slurp(f.dir + "/cut.err");
}

TEST(Faults, FullDiskStopsTheRunAndKeepsTheLastCheckpoint) {
  FullDiskRun f;
  f.dir = cli::scratchDir("full");
  Tmpfs disk(f.dir + "/disk", "size=4m");
  SKIP_WITHOUT_TMPFS(disk);
  runUntilTheDiskIsFull(f);
  EXPECT_EQ(cli::wait(f.refPid), 0);
  ASSERT_EQ(f.code, 1) << "an I/O failure while running\n" << f.err;
  EXPECT_NE(f.err.find("No space left on device"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find(f.cut + "/"), std::string::npos) << "names the file\n" << f.err;
  EXPECT_NO_THROW(readCheckpoint(f.cut + "/checkpoint.bin")) << "the last checkpoint survives";
  EXPECT_FALSE(fs::exists(f.cut + "/checkpoint.bin.tmp")) << "a failed write cleans up";
  EXPECT_FALSE(fs::exists(f.cut + "/summary.json"));
  // Every complete line is valid (the last one may be torn: see the next test).
  const std::string text = cli::slurp(f.cut + "/observables.jsonl");
  std::istringstream lines(text.substr(0, text.rfind('\n') + 1));
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(json::accept(line)) << line;
  }
}

// A failed log write is cut back to the last whole line, and --resume reads only the log's
// header, so a run stopped by a full disk resumes to the uninterrupted result.
TEST(Faults, FullDiskLeavesNoTornLineAndResumesToTheSameResult) {
  FullDiskRun f;
  f.dir = cli::scratchDir("full_resume");
  Tmpfs disk(f.dir + "/disk", "size=4m");
  SKIP_WITHOUT_TMPFS(disk);
  runUntilTheDiskIsFull(f);
  ASSERT_EQ(f.code, 1) << f.err;
  expectValidLineByLine(f.cut + "/observables.jsonl");
  fs::remove(f.dir + "/disk/filler");
  ASSERT_EQ(cli::wait(f.refPid), 0);
  const cli::Result resumed = cli::run({"run", "--resume", f.cut, "--threads", "1", "--quiet"});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expectSameResult(f.ref, f.cut);
}

TEST(Faults, FullOrReadOnlyOutputFolderIsRefusedBeforeAnyWork) {
  const std::string dir = cli::scratchDir("unwritable"), preset = dir + "/scene.json";
  cli::writeFile(preset, kScene);
  {
    Tmpfs ro(dir + "/ro", "size=1m", MS_RDONLY);
    SKIP_WITHOUT_TMPFS(ro);
    cli::Result r = cli::run(runArgs(preset, dir + "/ro/run"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("cannot create output folder '" + dir + "/ro/run'"), std::string::npos)
        << r.err;
    r = cli::run(runArgs(preset, dir + "/ro"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("'" + dir + "/ro' is not writable"), std::string::npos) << r.err;
  }
  Tmpfs full(dir + "/full", "size=256k");
  SKIP_WITHOUT_TMPFS(full);
  fillUp(dir + "/full/filler");
  const cli::Result r = cli::run(runArgs(preset, dir + "/full/run"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not writable (or the disk is full)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/full/run/observables.jsonl"));
  EXPECT_FALSE(fs::exists(dir + "/full/run/.shearlab-write-test")) << "the probe is removed";
}

TEST(Faults, FileInTheWayOfTheOutputFolderIsRefused) {
  const std::string dir = cli::scratchDir("in_the_way"), preset = dir + "/scene.json";
  cli::writeFile(preset, kScene);
  cli::writeFile(dir + "/blocker", "not a folder\n");
  for (const std::string& out : {dir + "/blocker", dir + "/blocker/run"}) {
    const cli::Result r = cli::run(runArgs(preset, out));
    EXPECT_EQ(r.code, 2) << out;
    EXPECT_NE(r.err.find("cannot create output folder '" + out + "': Not a directory"),
              std::string::npos)
        << r.err;
  }
  EXPECT_EQ(cli::slurp(dir + "/blocker"), "not a folder\n") << "left untouched";
  if (::getuid() != 0) {  // root ignores permission bits; the tmpfs test covers it then
    fs::create_directories(dir + "/locked");
    fs::permissions(dir + "/locked", fs::perms::owner_read | fs::perms::owner_exec);
    const cli::Result r = cli::run(runArgs(preset, dir + "/locked"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("is not writable"), std::string::npos) << r.err;
    fs::permissions(dir + "/locked", fs::perms::owner_all);
  }
}

TEST(Faults, HugeSceneIsRefusedBeforeAllocatingAndWritesNothing) {
  Scene huge;
  huge.N = 50000000;  // the schema's largest N
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0, available = 0;
  while (meminfo >> key >> kb)
    if (key == "MemAvailable:") available = kb * 1024;
  if (estimatedMemoryBytes(huge) < 0.8 * available)
    GTEST_SKIP() << "this machine could hold the largest N: nothing to refuse";
  const std::string dir = cli::scratchDir("huge"), preset = dir + "/huge.json";
  cli::writeFile(preset, R"({"N": 50000000})");
  const cli::Result r = cli::run(runArgs(preset, dir + "/out"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("field 'N' = 50000000 would need about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" GB of memory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing written";
}

// ---- resume folders that must be refused ----------------------------------------------------

// A finished short run to resume from.
std::string finishedRun(const std::string& name) {
  const std::string dir = cli::scratchDir(name), preset = dir + "/scene.json";
  cli::writeFile(preset, kScene);
  const cli::Result r = cli::run({"run", preset, "--out", dir + "/run", "--set", "strain=0.3",
                                  "--set", "Delta=0.001", "--threads", "1", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  return dir + "/run";
}

TEST(Faults, ResumeRefusesACheckpointOfAnotherVersionUnlessForced) {
  const std::string run = finishedRun("other_version");
  CheckpointFile ck = readCheckpoint(run + "/checkpoint.bin");
  json sceneJson = json::parse(ck.header.sceneJson);
  Scene base;
  base.name = sceneJson.at("name");
  sceneJson.erase("name");
  const Scene scene = sceneFromJson(sceneJson, "checkpoint", base);
  BinaryReader in(ck.payload.data(), ck.payload.size());
  auto sim = Simulation::restore(scene, in, 1);
  ck.header.version = "0.0.1-other";
  writeCheckpoint(run + "/checkpoint.bin", ck.header, *sim);

  const cli::Result refused = cli::run({"run", "--resume", run});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("was written by shearlab 0.0.1-other, this is " +
                             std::string(kVersion) + " (--force to try anyway)"),
            std::string::npos)
      << refused.err;
  const cli::Result forced = cli::run({"run", "--resume", run, "--force", "--quiet"});
  EXPECT_EQ(forced.code, 0) << forced.err;
}

TEST(Faults, ResumeOfAnotherScenesLogProceedsOnlyWithForce) {
  const std::string run = finishedRun("other_scene");
  std::string log = cli::slurp(run + "/observables.jsonl");
  const std::string hash = json::parse(log.substr(0, log.find('\n'))).at("scene_hash");
  log.replace(log.find(hash), hash.size(), std::string(hash.size(), 'f'));
  cli::writeFile(run + "/observables.jsonl", log);
  EXPECT_EQ(cli::run({"run", "--resume", run}).code, 2);
  const cli::Result forced = cli::run({"run", "--resume", run, "--force", "--quiet"});
  EXPECT_EQ(forced.code, 0) << forced.err;
}

TEST(Faults, DamagedCheckpointIsRefusedAndNothingIsTouched) {
  const std::string run = finishedRun("damaged");
  const std::string ck = cli::slurp(run + "/checkpoint.bin");
  const std::string log = cli::slurp(run + "/observables.jsonl");
  struct Damage {
    std::string bytes, expected;
  };
  std::string flipped = ck;
  flipped[flipped.size() / 3] ^= 0x01;
  for (const Damage& d :
       {Damage{ck.substr(0, ck.size() / 2), "corrupt or truncated"},
        Damage{ck.substr(0, 5), "empty or truncated"}, Damage{flipped, "checksum mismatch"},
        Damage{"{\"not\": \"a checkpoint\"}\n", "not a shearlab checkpoint"}}) {
    cli::writeFile(run + "/checkpoint.bin", d.bytes);
    const cli::Result r = cli::run({"run", "--resume", run, "--force"});
    EXPECT_EQ(r.code, 2) << d.expected;
    EXPECT_NE(r.err.find(d.expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(run + "/checkpoint.bin"), std::string::npos) << "names the file";
    EXPECT_EQ(cli::slurp(run + "/observables.jsonl"), log) << "the log is not truncated";
    EXPECT_EQ(cli::slurp(run + "/checkpoint.bin"), d.bytes) << "the checkpoint is kept as is";
  }
}

}  // namespace
}  // namespace shearlab
