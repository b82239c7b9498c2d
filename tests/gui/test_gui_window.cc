// The workbench window for real: a scripted session under xvfb-run (pause, step, edit mu_p,
// switch colour mode, screenshots, rewind, branch, quit), its pictures, its log and a headless
// replay of that log; and what the window says when there is no display.
#include <gtest/gtest.h>

#include <map>

#include "cli_support.h"
#include "engine/io/observable_log.h"
#include "render/png_io.h"

namespace shearlab {
namespace {

using namespace cli;

bool haveXvfb() {
  return std::system("command -v xvfb-run > /dev/null 2>&1") == 0;
}

bool underCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

#define REQUIRE_XVFB()                                                                     \
  do {                                                                                     \
    if (!haveXvfb()) {                                                                     \
      if (underCi()) FAIL() << "xvfb-run is missing under CI=true (apt-get install xvfb)"; \
      GTEST_SKIP() << "xvfb-run is missing (apt-get install xvfb xauth)";                  \
    }                                                                                      \
  } while (0)

const std::string kDemo = std::string(SHEARLAB_PRESETS) + "/demo.json";

// Share of pixels that differ from the image's most common colour (the background).
double nonBackgroundShare(const RgbaImage& img) {
  std::map<uint32_t, size_t> counts;
  for (size_t k = 0; k + 3 < img.pixels.size(); k += 4)
    ++counts[img.pixels[k] | img.pixels[k + 1] << 8 | img.pixels[k + 2] << 16];
  size_t most = 0;
  for (const auto& [c, n] : counts) most = std::max(most, n);
  return 1.0 - double(most) / double(img.width * img.height);
}

double differingShare(const RgbaImage& a, const RgbaImage& b) {
  size_t differ = 0;
  for (size_t k = 0; k + 3 < a.pixels.size(); k += 4)
    if (a.pixels[k] != b.pixels[k] || a.pixels[k + 1] != b.pixels[k + 1] ||
        a.pixels[k + 2] != b.pixels[k + 2])
      ++differ;
  return double(differ) / double(a.width * a.height);
}

Result guiUnderXvfb(const std::string& dir, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"gui"};
  all.insert(all.end(), args.begin(), args.end());
  std::string cmd = "xvfb-run -a -s '-screen 0 1280x800x24' '" + kBinary + "'";
  for (const auto& a : all) cmd += " '" + a + "'";
  cmd += " > '" + dir + "/gui.out' 2> '" + dir + "/gui.err'";
  const int status = std::system(cmd.c_str());
  return {exitCode(status), slurp(dir + "/gui.err")};
}

TEST(GuiWindow, ScriptedSessionDrawsEditsRewindsBranchesAndItsLogReplays) {
  REQUIRE_XVFB();
  const std::string dir = scratchDir("gui_session");
  const std::string runDir = dir + "/run", branch = dir + "/branch";
  // Steps, not seconds: the session is the same on a fast and a slow machine.
  writeFile(dir + "/session.txt",
            "step 3000          # through the preparation into the shear\n"
            "set mu_p 1.0\n"
            "step 14000         # past the rewind point at strain 0.5\n"
            "color contacts\n"
            "screenshot " +
                dir +
                "/contacts.png\n"
                "color nonaffine\n"
                "screenshot " +
                dir +
                "/nonaffine.png\n"
                "rewind 1           # back to strain 0.5, after the edit\n"
                "branch " +
                branch +
                "\n"
                "set J 0.02\n"
                "step 3000\n"
                "quit\n");
  const Result r = guiUnderXvfb(
      dir, {kDemo, "--out", runDir, "--script", dir + "/session.txt", "--size", "1280x800"});
  ASSERT_EQ(r.code, 0) << r.err;

  const RgbaImage contacts = readPng(dir + "/contacts.png");
  const RgbaImage nonaffine = readPng(dir + "/nonaffine.png");
  ASSERT_EQ(contacts.width, 1280);
  ASSERT_EQ(contacts.height, 800);
  EXPECT_GT(nonBackgroundShare(contacts), 0.2) << "the window is (nearly) blank";
  EXPECT_GT(differingShare(contacts, nonaffine), 0.05) << "the colour mode did not change the view";

  const LogContents log = readObservableLog(runDir + "/observables.jsonl");
  bool edited = false;
  for (const auto& e : log.events)
    edited = edited || (e.value("event", "") == "set" && e.value("field", "") == "mu_p" &&
                        e.value("source", "") == "script" && e.at("new") == 1.0);
  EXPECT_TRUE(edited) << "no mu_p event from the script in the window's log";
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.back().value("event", ""), "rewind");
  EXPECT_NEAR(log.events.back().at("strain").get<double>(), 0.5, 0.01);

  const LogContents child = readObservableLog(branch + "/observables.jsonl");
  EXPECT_EQ(child.header.at("parent").at("run"), fs::absolute(runDir).lexically_normal().string());
  ASSERT_FALSE(child.samples.empty());
  EXPECT_GT(child.samples.back().strain, child.header.at("parent").at("strain").get<double>());

  // The branch's log holds the whole history (edits of the window included): replayed headless
  // from scratch, every sample comes out the same.
  const Result replay = cli::run({"replay", branch, "--out", dir + "/replay"});
  EXPECT_EQ(replay.code, 0) << replay.err;
}

TEST(GuiWindow, WithoutADisplayItExitsWithTwoAndNamesTheHeadlessWay) {
  const std::string dir = scratchDir("gui_nodisplay");
  const std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY '" + kBinary + "' gui '" + kDemo +
                          "' --out '" + dir + "/run' 2> '" + dir + "/err'";
  EXPECT_EQ(exitCode(std::system(cmd.c_str())), 2);
  const std::string err = slurp(dir + "/err");
  EXPECT_NE(err.find("no display"), std::string::npos) << err;
  EXPECT_NE(err.find("shearlab run PRESET --frames"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/run/observables.jsonl")) << "nothing is run without a window";
}

TEST(GuiWindow, ABadScriptLineIsNamedBeforeAnythingRuns) {
  const std::string dir = scratchDir("gui_badscript");
  writeFile(dir + "/bad.txt", "pause\nstep 5\ncolour nonsense\n");
  const Result r = run({"gui", kDemo, "--out", dir + "/run", "--script", dir + "/bad.txt"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("script line 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nonaffine"), std::string::npos) << "lists the known modes: " << r.err;
  EXPECT_FALSE(fs::exists(dir + "/run/observables.jsonl"));
}

// `shearlab gui NAME` finds a preset by name as `shearlab run NAME` does (ui/preset_lookup.h):
// from a folder without presets/, demo is the source tree's (or the installed) demo.json.
TEST(GuiWindow, OpensAPresetByNameAndNamesWhereItLookedForAnUnknownOne) {
  REQUIRE_XVFB();
  const std::string dir = scratchDir("gui_by_name");
  writeFile(dir + "/quit.txt", "quit\n");
  auto gui = [&](const std::string& preset, const std::string& out) {
    const std::string cmd = "cd '" + dir + "' && xvfb-run -a -s '-screen 0 1280x800x24' '" +
                            kBinary + "' gui " + preset + " --out '" + out + "' --script '" + dir +
                            "/quit.txt' > '" + dir + "/gui.out' 2> '" + dir + "/gui.err'";
    return Result{exitCode(std::system(cmd.c_str())), slurp(dir + "/gui.err")};
  };
  const Result byName = gui("demo", dir + "/run");
  ASSERT_EQ(byName.code, 0) << byName.err;
  EXPECT_EQ(readObservableLogHeader(dir + "/run/observables.jsonl").at("parameters").at("N"), 400);
  const Result unknown = gui("no-such-preset", dir + "/unknown");
  EXPECT_EQ(unknown.code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("no preset named 'no-such-preset'"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("sliding"), std::string::npos) << "lists the presets found";
  EXPECT_FALSE(fs::exists(dir + "/unknown/observables.jsonl"));
}

}  // namespace
}  // namespace shearlab
