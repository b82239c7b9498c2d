// `cmake --install BUILD --prefix P`: the executables in P/bin, the presets in
// P/share/shearlab/presets, the figures script in P/share/shearlab/figures, the man page in
// P/share/man/man1; the installed shearlab finds
// presets by name from any folder (./presets first, then the installed ones).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"
#include "engine/io/observable_log.h"
#include "python_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

struct Shell {
  int code;
  std::string out;
};

// `command` in sh, stdout and stderr together.
Shell shell(const std::string& command, const std::string& dir) {
  const std::string out = dir + "/shell_output.txt";
  const int status = std::system(("(" + command + ") > '" + out + "' 2>&1").c_str());
  return {cli::exitCode(status), cli::slurp(out)};
}

class Install : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = cli::scratchDir("install");
    prefix_ = root_ + "/prefix";
    const Shell installed = shell(
        "cmake --install '" + std::string(SHEARLAB_BUILD_DIR) + "' --prefix '" + prefix_ + "'",
        root_);
    installCode_ = installed.code;
    installOutput_ = installed.out;
  }
  void SetUp() override { ASSERT_EQ(installCode_, 0) << installOutput_; }
  static std::string root_, prefix_, installOutput_;
  static int installCode_;
};
std::string Install::root_, Install::prefix_, Install::installOutput_;
int Install::installCode_ = -1;

TEST_F(Install, PutsTheExecutablesPresetsAndManPageInTheUsualPlaces) {
  EXPECT_TRUE(fs::is_regular_file(prefix_ + "/bin/shearlab"));
#ifdef SHEARLAB_HAVE_GUI
  if (fs::exists(std::string(SHEARLAB_BUILD_DIR) + "/shearlab-gui")) {  // built, not only defined
    EXPECT_TRUE(fs::is_regular_file(prefix_ + "/bin/shearlab-gui"));
  }
#endif
  for (const char* preset : {"demo", "sliding", "rolling", "frictionless"})
    EXPECT_TRUE(fs::is_regular_file(prefix_ + "/share/shearlab/presets/" + preset + ".json"))
        << preset;
  for (const char* script : {"shearlab_figures.py", "fitting.py", "sweep_figures.py"})
    EXPECT_TRUE(fs::is_regular_file(prefix_ + "/share/shearlab/figures/" + script)) << script;
  EXPECT_FALSE(fs::exists(prefix_ + "/share/shearlab/figures/__pycache__"));
#ifdef SHEARLAB_HAVE_MAN
  const std::string man = prefix_ + "/share/man/man1/shearlab.1";
  ASSERT_TRUE(fs::is_regular_file(man)) << installOutput_;
  const std::string page = cli::slurp(man);
  EXPECT_NE(page.find(".TH SHEARLAB \"1\""), std::string::npos) << page.substr(0, 400);
  if (std::system("command -v man > /dev/null 2>&1") == 0) {
    // man renders it; each subcommand's own help is in it.
    const Shell shown = shell("MANPAGER=cat MANWIDTH=100 man -l '" + man + "'", root_);
    EXPECT_EQ(shown.code, 0) << shown.out;
    for (const char* part :
         {"shearlab run", "shearlab analyse", "shearlab replay", "shearlab render", "shearlab gui",
          "shearlab plot", "shearlab figures", "shearlab sweep", "shearlab schema",
          "shearlab version", "--dump-every", "--dump-contacts", "SHEARLAB_FONT", "COMMANDS"})
      EXPECT_NE(shown.out.find(part), std::string::npos) << part << "\n" << shown.out;
  }
#else
  GTEST_LOG_(INFO) << "built without help2man: no man page to check";
#endif
}

TEST_F(Install, TheInstalledShearlabRunsAPresetByNameFromAnyFolder) {
  const std::string elsewhere = root_ + "/elsewhere", out = root_ + "/demo_run";
  fs::create_directories(elsewhere);
  const std::string bin = prefix_ + "/bin/shearlab";
  const Shell run = shell("cd '" + elsewhere + "' && '" + bin +
                              "' run demo --set strain=0.2 --quiet --out '" + out + "'",
                          root_);
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  EXPECT_EQ(readObservableLogHeader(out + "/observables.jsonl").at("parameters").at("N"), 400);

  // A preset only the installed folder holds is found there (not in the source tree).
  fs::copy_file(prefix_ + "/share/shearlab/presets/demo.json",
                prefix_ + "/share/shearlab/presets/only-installed.json");
  const Shell installedOnly =
      shell("cd '" + elsewhere + "' && '" + bin +
                "' run only-installed --set strain=0.1 --quiet --out '" + root_ + "/installed_run'",
            root_);
  EXPECT_EQ(installedOnly.code, 0) << installedOnly.out;

  // ./presets comes first.
  fs::create_directories(elsewhere + "/presets");
  cli::writeFile(elsewhere + "/presets/demo.json",
                 R"({"N": 100, "seed": 3, "mu_p": 0.5, "J": 0.01, "strain": 0.1})");
  const Shell local = shell(
      "cd '" + elsewhere + "' && '" + bin + "' run demo --quiet --out '" + root_ + "/local_run'",
      root_);
  ASSERT_EQ(local.code, 0) << local.out;
  EXPECT_EQ(
      readObservableLogHeader(root_ + "/local_run/observables.jsonl").at("parameters").at("N"),
      100);

  // An unknown name: exit 2, the folders searched and the presets found.
  const Shell unknown =
      shell("cd '" + elsewhere + "' && '" + bin + "' run no-such-preset --out x", root_);
  EXPECT_EQ(unknown.code, 2) << unknown.out;
  for (const std::string& part :
       {std::string("no preset named 'no-such-preset'"), std::string("presets"),
        fs::weakly_canonical(prefix_ + "/share/shearlab/presets").string(), std::string("demo"),
        std::string("sliding"), std::string("only-installed")})
    EXPECT_NE(unknown.out.find(part), std::string::npos) << part << "\n" << unknown.out;
  EXPECT_FALSE(fs::exists(elsewhere + "/x")) << "nothing is written for an unknown preset";
}

TEST_F(Install, TheInstalledShearlabRunsTheInstalledFiguresScript) {
  // The installed copy comes first in the search path (ui/figures_command.h): marked here, it is
  // the one that answers. A folder without sweep.csv is the script's own error (exit 2), given
  // before it imports matplotlib.
  const std::string script = prefix_ + "/share/shearlab/figures/shearlab_figures.py";
  ASSERT_TRUE(fs::is_regular_file(script));
  cli::writeFile(script, "print('the installed copy')\n" + cli::slurp(script));
  const std::string empty = root_ + "/not_a_sweep";
  fs::create_directories(empty);
  const Shell run = shell("cd / && '" + prefix_ + "/bin/shearlab' figures '" + empty + "'", root_);
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("the installed copy"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("holds no sweep.csv"), std::string::npos) << run.out;
  EXPECT_FALSE(fs::exists(prefix_ + "/share/shearlab/figures/__pycache__"))
      << "the script writes no bytecode into the prefix";
}

}  // namespace
}  // namespace shearlab
