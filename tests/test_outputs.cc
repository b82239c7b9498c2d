// The files a run writes, read by the tools users already have: final.xyz and trajectory.xyz
// by ASE (and shearlab's own reader in any column order), observables.jsonl by pandas.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "engine/io/observable_log.h"
#include "engine/io/trajectory.h"
#include "engine/io/xyz.h"
#include "python_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char kTiny[] = R"({"description": "tiny test scene", "N": 120, "mu_p": 0.5, "J": 0.05,
  "strain": 0.6, "preparation": "direct", "sample_every": 0.05, "transient_block": 0.2,
  "error_block": 0.1, "bulk_margin": 1.0, "seed": 5})";

// One finished tiny run shared by the tests that only read its files.
const std::string& tinyRun() {
  static const std::string dir = [] {
    const std::string d = cli::scratchDir("outputs_tiny");
    cli::writeFile(d + "/tiny.json", kTiny);
    const cli::Result r = cli::run(
        {"run", d + "/tiny.json", "--out", d + "/run", "--threads", "1", "--dump-every", "0.2"});
    EXPECT_EQ(r.code, 0) << r.err;
    return d + "/run";
  }();
  return dir;
}

TEST(Xyz, AseReadsFinalStateWithPositionsRadiiAndKinds) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("ase");
  const std::string run = tinyRun();
  const Snapshot s = readExtendedXyz(run + "/final.xyz");
  const auto py = python::run(R"(
import json, sys
import ase.io
a = ase.io.read(sys.argv[1])
print(json.dumps({"symbols": sorted(set(a.get_chemical_symbols())), "pbc": [bool(p) for p in a.pbc],
                  "cell": a.cell[:].tolist(), "x": a.positions[:, 0].tolist(),
                  "y": a.positions[:, 1].tolist(), "radius": a.arrays["radius"].tolist(),
                  "kind": a.arrays["kind"].tolist(), "id": a.arrays["id"].tolist(),
                  "omega": a.arrays["omega"].tolist(),
                  "strain": float(a.info["Strain"]), "step": int(a.info["Step"])}))
)",
                              cli::scratchDir("ase_final"), "'" + run + "/final.xyz'");
  ASSERT_EQ(py.code, 0) << py.out;
  const json a = json::parse(py.out);
  EXPECT_EQ(a["symbols"], json::array({"X"})) << "every grain is ASE's dummy species";
  EXPECT_EQ(a["pbc"], json::array({true, false, false}));
  EXPECT_DOUBLE_EQ(a["cell"][0][0].get<double>(), s.Lx);
  ASSERT_EQ(a["x"].size(), s.size());
  size_t counts[3] = {0, 0, 0};
  for (size_t k = 0; k < s.size(); ++k) {
    const size_t id = a["id"][k];
    EXPECT_DOUBLE_EQ(a["x"][k].get<double>(), s.x[id]) << k;
    EXPECT_DOUBLE_EQ(a["y"][k].get<double>(), s.y[id]) << k;
    EXPECT_DOUBLE_EQ(a["radius"][k].get<double>(), s.R[id]) << k;
    ASSERT_EQ(a["omega"][k].size(), 3u) << "omega is the vector (0, 0, omega)";
    EXPECT_DOUBLE_EQ(a["omega"][k][2].get<double>(), s.w[id]) << k;
    EXPECT_DOUBLE_EQ(a["omega"][k][0].get<double>(), 0.0) << k;
    const int kind = a["kind"][k];
    EXPECT_EQ(kind, s.kind[id]) << k;
    ASSERT_TRUE(kind >= 0 && kind <= 2) << kind;
    ++counts[kind];
  }
  EXPECT_EQ(counts[0], 120u) << "free disks";
  EXPECT_GT(counts[1], 0u) << "bottom wall grains";
  EXPECT_GT(counts[2], 0u) << "top wall grains";
  EXPECT_DOUBLE_EQ(a["strain"].get<double>(), s.strain);
  EXPECT_EQ(a["step"].get<int64_t>(), s.step);
}

// OVITO is not in Debian, so this checks the file against OVITO's documented extended-XYZ
// rules (ovito.org/manual/reference/file_formats/input/xyz.html): the two mandatory keys, no
// blank around '=', and every column whose name is one of OVITO's standard names has the type
// and width of its table, so it lands in the standard property (Position, Radius, ...).
TEST(Xyz, FollowsOvitosDocumentedExtendedXyzRules) {
  const std::string run = tinyRun();
  std::ifstream f(run + "/final.xyz");
  std::string count, comment;
  std::getline(f, count);
  std::getline(f, comment);
  EXPECT_EQ(comment.find(" ="), std::string::npos);
  EXPECT_EQ(comment.find("= "), std::string::npos);
  EXPECT_EQ(comment.rfind("Lattice=\"", 0), 0u) << comment;
  EXPECT_NE(comment.find(" Properties="), std::string::npos);
  EXPECT_NE(comment.find(" pbc=\"T F F\""), std::string::npos);
  EXPECT_NE(comment.find(" Origin=\""), std::string::npos);
  // OVITO's table of standard column specifications (the names shearlab writes or could).
  const std::map<std::string, std::string> ovito = {
      {"species", "S:1"}, {"pos", "R:3"},    {"velo", "R:3"},   {"radius", "R:1"},
      {"id", "I:1"},      {"omega", "R:3"},  {"force", "R:3"},  {"mass", "R:1"},
      {"color", "R:3"},   {"spin", "R:1"},   {"type", "I:1"},   {"strain", "R:6"},
      {"stress", "R:6"},  {"torque", "R:3"}, {"cluster", "I:1"}};
  std::vector<std::string> parts;
  std::stringstream in(kXyzProperties);
  for (std::string p; std::getline(in, p, ':');) parts.push_back(p);
  ASSERT_EQ(parts.size() % 3, 0u);
  int columns = 0;
  std::set<std::string> standard;
  for (size_t k = 0; k < parts.size(); k += 3) {
    columns += std::stoi(parts[k + 2]);
    const auto it = ovito.find(parts[k]);
    if (it == ovito.end()) continue;  // a user-defined property of the same name (kind, theta)
    EXPECT_EQ(parts[k + 1] + ":" + parts[k + 2], it->second) << parts[k];
    standard.insert(parts[k]);
  }
  EXPECT_EQ(standard, (std::set<std::string>{"species", "pos", "velo", "radius", "id", "omega"}));
  // Text columns only for the species; every grain line has the declared number of columns.
  std::string line;
  std::getline(f, line);
  std::istringstream tokens(line);
  int n = 0;
  for (std::string t; tokens >> t;) ++n;
  EXPECT_EQ(n, columns) << line;
}

TEST(Xyz, ReadsColumnsInAnyOrderWithExtraColumns) {
  const std::string dir = cli::scratchDir("xyz_order");
  // As OVITO or ASE might re-write it: other order, an extra column, no velocities, no ids.
  cli::writeFile(dir + "/s.xyz",
                 "3\n"
                 "properties=radius:R:1:Color:R:3:kind:I:1:species:S:1:pos:R:3 lattice=\"8.0 0 0 "
                 "0 4 0 0 0 1\" pbc=\"T F F\" Strain=1.5 Step=42\n"
                 "0.5 1 0 0 2 X 1.0 0.5 0.0\n"
                 "0.6 0 1 0 0 X 2.0 1.5 0.0\n"
                 "0.4 0 0 1 1 X 3.0 2.5 0.0\n");
  const Snapshot s = readExtendedXyz(dir + "/s.xyz");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s.Lx, 8.0);
  EXPECT_DOUBLE_EQ(s.strain, 1.5);
  EXPECT_EQ(s.step, 42);
  EXPECT_DOUBLE_EQ(s.x[1], 2.0);
  EXPECT_DOUBLE_EQ(s.y[2], 2.5);
  EXPECT_DOUBLE_EQ(s.R[0], 0.5);
  EXPECT_EQ(s.kind[0], 2);
  EXPECT_EQ(s.kind[1], 0);
  EXPECT_EQ(s.kind[2], 1);
  EXPECT_DOUBLE_EQ(s.vx[0], 0.0);
}

TEST(Xyz, ReadsShearlabsOlderSpeciesLayout) {
  const std::string dir = cli::scratchDir("xyz_old");
  cli::writeFile(dir + "/old.xyz",
                 "3\n"
                 "Lattice=\"8 0 0 0 4 0 0 0 1\" Origin=\"0 0 -0.5\" "
                 "Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:1:theta:R:1:id:I:1 "
                 "pbc=\"T F F\" Time=2 Strain=0.5\n"
                 "T 1 3 0 0.5 0.1 0 0 0 0 2\n"
                 "F 2 2 0 0.5 0.2 0 0 0.3 0 0\n"
                 "B 3 1 0 0.5 0 0 0 0 0.7 1\n");
  const Snapshot s = readExtendedXyz(dir + "/old.xyz");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.kind[0], 0);
  EXPECT_EQ(s.kind[1], 1);
  EXPECT_EQ(s.kind[2], 2);
  EXPECT_DOUBLE_EQ(s.vx[0], 0.2);
  EXPECT_DOUBLE_EQ(s.w[0], 0.3);
  EXPECT_DOUBLE_EQ(s.theta[1], 0.7);
}

TEST(Xyz, RefusesFilesWithoutPositionsOrWithDuplicateIds) {
  const std::string dir = cli::scratchDir("xyz_bad");
  cli::writeFile(dir + "/nopos.xyz",
                 "1\nLattice=\"8 0 0 0 4 0 0 0 1\" Properties=radius:R:1\n0.5\n");
  EXPECT_THROW(readExtendedXyz(dir + "/nopos.xyz"), std::runtime_error);
  cli::writeFile(dir + "/dup.xyz",
                 "2\nLattice=\"8 0 0 0 4 0 0 0 1\" Properties=pos:R:2:radius:R:1:id:I:1\n"
                 "1 1 0.5 0\n2 2 0.5 0\n");
  EXPECT_THROW(readExtendedXyz(dir + "/dup.xyz"), std::runtime_error);
}

// Every line of the log, parsed in file order with the key order kept.
std::vector<nlohmann::ordered_json> logLines(const std::string& path) {
  std::vector<nlohmann::ordered_json> out;
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) out.push_back(nlohmann::ordered_json::parse(line));
  return out;
}

TEST(Log, EveryLineSaysWhatItIsAndSamplesShareKeysInOrder) {
  const auto lines = logLines(tinyRun() + "/observables.jsonl");
  ASSERT_GT(lines.size(), 2u);
  EXPECT_EQ(lines[0].begin().key(), "type");
  EXPECT_EQ(lines[0]["type"], "header");
  std::vector<std::string> expected = {"type"};
  for (const auto& [name, unused] : Sample{}.fields()) expected.push_back(name);
  for (size_t k = 1; k < lines.size(); ++k) {
    EXPECT_EQ(lines[k]["type"], "sample") << k;
    std::vector<std::string> keys;
    for (const auto& item : lines[k].items()) keys.push_back(item.key());
    EXPECT_EQ(keys, expected) << "line " << k + 1;
  }
  EXPECT_EQ(expected[1], "step");
  EXPECT_EQ(expected[3], "strain");
}

TEST(Log, PandasLoadsTheSamplesIntoOneRowPerSample) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("pandas");
  const std::string log = tinyRun() + "/observables.jsonl";
  // The three lines of docs/outputs.md, then the shape and the columns.
  const auto py = python::run(R"(
import sys, json
import pandas as pd
log = pd.read_json(sys.argv[1], lines=True)
df = log[log["type"] == "sample"].dropna(axis="columns", how="all")
print(json.dumps({"shape": list(df.shape), "columns": list(df.columns),
                  "strain_last": float(df["strain"].iloc[-1]), "step_last": int(df["step"].iloc[-1])}))
)",
                              cli::scratchDir("pandas_log"), "'" + log + "'");
  ASSERT_EQ(py.code, 0) << py.out;
  const json r = json::parse(py.out);
  const LogContents contents = readObservableLog(log);
  // The documented lines drop columns that are null in every sample (rigid_* when the
  // rigidity analysis is off).
  std::vector<std::string> columns = {"type"};
  const auto names = Sample{}.fields();
  for (size_t c = 0; c < names.size(); ++c) {
    bool any = false;
    for (const Sample& smp : contents.samples) any = any || std::isfinite(smp.fields()[c].second);
    if (any) columns.push_back(names[c].first);
  }
  EXPECT_EQ(r["shape"][0].get<size_t>(), contents.samples.size());
  EXPECT_EQ(r["columns"].get<std::vector<std::string>>(), columns);
  EXPECT_DOUBLE_EQ(r["strain_last"].get<double>(), contents.samples.back().strain);
  EXPECT_EQ(r["step_last"].get<int64_t>(), contents.samples.back().step);
}

TEST(Log, ReadsTheOlderLayoutWithoutTypes) {
  const std::string dir = cli::scratchDir("log_old");
  cli::writeFile(dir + "/observables.jsonl",
                 "{\"scene\": \"old\", \"scene_hash\": \"abc\"}\n"
                 "{\"D_normal\": 0.5, \"mu\": 0.4, \"step\": 10, \"strain\": 0.1}\n"
                 "{\"D_normal\": 0.5, \"mu\": 0.5, \"step\": 20, \"strain\": 0.2}\n");
  const LogContents log = readObservableLog(dir + "/observables.jsonl");
  EXPECT_EQ(log.header.at("scene"), "old");
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[1].step, 20);
  EXPECT_DOUBLE_EQ(log.samples[1].mu, 0.5);
  EXPECT_EQ(readObservableLogHeader(dir + "/observables.jsonl").at("scene_hash"), "abc");
}

TEST(Trajectory, ResumeCutsTornAndLaterFramesOff) {
  const std::string dir = cli::scratchDir("trajectory_unit");
  const std::string file = dir + "/trajectory.xyz";
  Snapshot s;
  s.Lx = 5;
  s.x = {1, 2}, s.y = {1, 2}, s.R = {0.5, 0.5}, s.vx = {0, 0}, s.vy = {0, 0}, s.w = {0, 0},
  s.theta = {0, 0}, s.kind = {0, 1};
  {
    TrajectoryWriter w = TrajectoryWriter::create(file);
    for (int64_t step : {0, 10, 20, 30}) {
      s.step = step;
      w.append(s);
    }
  }
  const std::string whole = cli::slurp(file);
  cli::writeFile(file, whole.substr(0, whole.size() - 7));  // the last frame torn
  {
    TrajectoryWriter w = TrajectoryWriter::resume(file, 30);
    EXPECT_EQ(w.frames(), 3);
  }
  ASSERT_EQ(readExtendedXyzFrames(file).size(), 3u);
  {
    TrajectoryWriter w = TrajectoryWriter::resume(file, 15);  // checkpoint at step 15
    EXPECT_EQ(w.frames(), 2);
    s.step = 20;
    w.append(s);
  }
  const auto frames = readExtendedXyzFrames(file);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].step, 20);
  EXPECT_EQ(cli::slurp(file), whole.substr(0, cli::slurp(file).size()));
}

TEST(Trajectory, InterruptedAndResumedRunWritesEveryFrameOnce) {
  const std::string dir = cli::scratchDir("trajectory_resume");
  cli::writeFile(dir + "/tiny.json", kTiny);
  const std::vector<std::string> common = {"--threads",    "1",    "--set",          "strain=3",
                                           "--dump-every", "0.25", "--dump-contacts"};
  auto args = [&](const std::string& out) {
    std::vector<std::string> a = {"run", dir + "/tiny.json", "--out", out};
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  const std::string ref = dir + "/ref", cut = dir + "/cut";
  ASSERT_EQ(cli::run(args(ref)).code, 0);
  const pid_t pid = cli::start(args(cut), dir + "/cut_err.txt");
  // Interrupt once a few frames are written.
  ASSERT_TRUE(cli::waitFor(
      [&] {
        return fs::exists(cut + "/trajectory.xyz") &&
               fs::file_size(cut + "/trajectory.xyz") > 4 * fs::file_size(ref + "/final.xyz");
      },
      60));
  kill(pid, SIGINT);
  ASSERT_EQ(cli::wait(pid), 130) << cli::slurp(dir + "/cut_err.txt");
  const auto atStop = readExtendedXyzFrames(cut + "/trajectory.xyz");
  const auto whole = readExtendedXyzFrames(ref + "/trajectory.xyz");
  EXPECT_LT(atStop.size(), whole.size()) << "stopped too late to test";

  const cli::Result resumed = cli::run({"run", "--resume", cut});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const auto frames = readExtendedXyzFrames(cut + "/trajectory.xyz");
  ASSERT_EQ(frames.size(), whole.size());
  ASSERT_GE(frames.size(), 12u) << "strain 0, 0.25, ... up to 3";
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_NEAR(frames[k].strain, 0.25 * static_cast<double>(k), 1e-3) << k;
    EXPECT_EQ(frames[k].step, frames[1].step * static_cast<int64_t>(k)) << k;
    EXPECT_EQ(frames[k].size(), frames[0].size());
  }
  EXPECT_EQ(cli::firstDifference(cut + "/trajectory.xyz", ref + "/trajectory.xyz"), "");

  // --dump-contacts: one block of trajectory.contacts per frame, same steps, no duplicate,
  // cut back and continued like the frames.
  const auto blocks = readContactsFrames(cut + "/trajectory.contacts");
  ASSERT_EQ(blocks.size(), frames.size());
  size_t contacts = 0;
  for (size_t k = 0; k < blocks.size(); ++k) {
    EXPECT_EQ(blocks[k].step, frames[k].step) << k;
    EXPECT_DOUBLE_EQ(blocks[k].strain, frames[k].strain) << k;
    if (k > 0) {
      EXPECT_GT(blocks[k].step, blocks[k - 1].step) << "duplicate block at " << k;
    }
    for (const auto& c : blocks[k].contacts) {
      EXPECT_LT(static_cast<size_t>(c.i), frames[k].size());
      EXPECT_LT(static_cast<size_t>(c.j), frames[k].size());
    }
    contacts += blocks[k].contacts.size();
  }
  EXPECT_GT(contacts, frames.size()) << "the blocks hold no contacts";
  EXPECT_EQ(cli::firstDifference(cut + "/trajectory.contacts", ref + "/trajectory.contacts"), "");
  // A block alone is a final.contacts: the last one is the final state's contacts.
  Snapshot last = readExtendedXyz(ref + "/final.xyz");
  readContacts(ref + "/final.contacts", last);
  EXPECT_EQ(last.contacts.size(), blocks.back().contacts.size());
  EXPECT_EQ(readObservableLogHeader(cut + "/observables.jsonl").at("trajectory").at("contacts"),
            "trajectory.contacts");

  if (!python::missing("ase").empty()) {
    if (python::underCi()) FAIL() << python::missing("ase");
    return;
  }
  const auto py = python::run(R"(
import sys
import ase.io
print(len(list(ase.io.iread(sys.argv[1], index=":"))))
)",
                              dir, "'" + cut + "/trajectory.xyz'");
  ASSERT_EQ(py.code, 0) << py.out;
  EXPECT_EQ(std::stoul(py.out), frames.size()) << "ASE reads the trajectory frame by frame";
  // The reader of docs/outputs.md ("Contacts of every frame"), line for line.
  const auto contactsPy = python::run(R"(
import sys
import numpy as np
def read_contacts(path):
    frames, lines, k = [], open(path).read().splitlines(), 0
    while k < len(lines):
        head = dict(w.split("=", 1) for w in lines[k][1:].split() if "=" in w)
        n = int(head["Contacts"])
        rows = np.loadtxt(lines[k + 1:k + 1 + n], ndmin=2) if n else np.empty((0, 7))
        frames.append((int(head["Step"]), rows))
        k += 1 + n
    return frames
frames = read_contacts(sys.argv[1])
print(len(frames), sum(len(rows) for _, rows in frames), frames[-1][0])
)",
                                      dir, "'" + cut + "/trajectory.contacts'");
  ASSERT_EQ(contactsPy.code, 0) << contactsPy.out;
  EXPECT_EQ(contactsPy.out, std::to_string(blocks.size()) + " " + std::to_string(contacts) + " " +
                                std::to_string(blocks.back().step) + "\n");
}

TEST(Trajectory, ContactsAreCutBackToTheFramesBothFilesHold) {
  const std::string dir = cli::scratchDir("trajectory_contacts_unit");
  const std::string file = dir + "/trajectory.xyz", contacts = dir + "/trajectory.contacts";
  Snapshot s;
  s.Lx = 5;
  s.x = {1, 2, 3}, s.y = {1, 2, 1}, s.R = {0.5, 0.5, 0.5}, s.vx = {0, 0, 0}, s.vy = {0, 0, 0},
  s.w = {0, 0, 0}, s.theta = {0, 0, 0}, s.kind = {0, 0, 1};
  {
    TrajectoryWriter w = TrajectoryWriter::create(file, true);
    EXPECT_EQ(w.contactsPath(), contacts);
    for (int64_t step : {0, 10, 20, 30}) {
      s.step = step;
      s.contacts.assign(static_cast<size_t>(step / 10), {0, 1, 1.5, 0.25, 1, 0, step == 20});
      w.append(s);
    }
  }
  const std::string wholeContacts = cli::slurp(contacts);
  auto blocks = readContactsFrames(contacts);
  ASSERT_EQ(blocks.size(), 4u);
  EXPECT_EQ(blocks[2].step, 20);
  ASSERT_EQ(blocks[2].contacts.size(), 2u);
  EXPECT_TRUE(blocks[2].contacts[1].sliding);
  EXPECT_DOUBLE_EQ(blocks[3].contacts[0].fn, 1.5);

  // The last contacts block torn: frame 30 goes from both files.
  cli::writeFile(contacts, wholeContacts.substr(0, wholeContacts.size() - 5));
  {
    TrajectoryWriter w = TrajectoryWriter::resume(file, 30, true);
    EXPECT_EQ(w.frames(), 3);
  }
  EXPECT_EQ(readExtendedXyzFrames(file).size(), 3u);
  EXPECT_EQ(readContactsFrames(contacts).size(), 3u);
  // A checkpoint at step 15: frames 0 and 10 stay; the run continues with 20.
  {
    TrajectoryWriter w = TrajectoryWriter::resume(file, 15, true);
    EXPECT_EQ(w.frames(), 2);
    s.step = 20;
    s.contacts.assign(2, {0, 1, 1.5, 0.25, 1, 0, true});
    w.append(s);
  }
  blocks = readContactsFrames(contacts);
  const auto frames = readExtendedXyzFrames(file);
  ASSERT_EQ(blocks.size(), 3u);
  ASSERT_EQ(frames.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(blocks[k].step, frames[k].step);
  EXPECT_EQ(cli::slurp(contacts), wholeContacts.substr(0, cli::slurp(contacts).size()));
  // A contacts file that lost its blocks (deleted): the frames are cut to what both hold.
  fs::remove(contacts);
  {
    TrajectoryWriter w = TrajectoryWriter::resume(file, 30, true);
    EXPECT_EQ(w.frames(), 0);
  }
  EXPECT_EQ(cli::slurp(file), "");
  EXPECT_EQ(cli::slurp(contacts), "");
  // A torn block is an error for the reader, naming the file.
  cli::writeFile(contacts, wholeContacts.substr(0, wholeContacts.size() - 5));
  EXPECT_THROW(readContactsFrames(contacts), std::runtime_error);
}

TEST(Trajectory, DumpEveryIsRefusedOnResumeAndWhenNotPositive) {
  const std::string dir = cli::scratchDir("trajectory_bad");
  cli::writeFile(dir + "/tiny.json", kTiny);
  const cli::Result bad =
      cli::run({"run", dir + "/tiny.json", "--out", dir + "/r", "--dump-every", "0"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--dump-every"), std::string::npos) << bad.err;
  EXPECT_EQ(cli::run({"run", "--resume", dir + "/r", "--dump-every", "0.1"}).code, 2);
  EXPECT_EQ(cli::run({"run", "--resume", dir + "/r", "--dump-contacts"}).code, 2);
  const cli::Result alone =
      cli::run({"run", dir + "/tiny.json", "--out", dir + "/r", "--dump-contacts"});
  EXPECT_EQ(alone.code, 2);
  EXPECT_NE(alone.err.find("--dump-contacts needs --dump-every"), std::string::npos) << alone.err;
  EXPECT_FALSE(fs::exists(dir + "/r"));
}

}  // namespace
}  // namespace shearlab
