// `shearlab figures DIR`: every PNG and fits.json from a synthetic sweep.csv with known answers
// (tools/figures/synthetic_sweep.py, so these tests need no sweep to run), notes instead of a
// crash for a sweep that cannot support a figure, clear errors for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.h"
#include "figures_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Every figure of a sweep with several mu_p and J: the contract with docs/figures.md.
const char* const kFigures[] = {"phase_diagram.png", "dissipation_ratio.png", "roll_slid_ratio.png",
                                "L_vs_J.png",        "chi_vs_J.png",          "LT_over_L.png",
                                "LR_over_L.png",     "flow_curves.png",       "boyer.png"};

struct Shell {
  int code;
  std::string out;  // stdout and stderr
};

Shell shell(const std::string& command, const std::string& outFile) {
  const int status = std::system(("(" + command + ") > '" + outFile + "' 2>&1").c_str());
  return {cli::exitCode(status), cli::slurp(outFile)};
}

// A synthetic sweep in `dir`; `options` go to synthetic_sweep.py.
void synthesise(const std::string& dir, const std::string& options) {
  const Shell s = shell("'" + python::interpreter() + "' -B '" + figures::kToolsDir +
                            "/synthetic_sweep.py' '" + dir + "' " + options,
                        dir + "/synth.out");
  ASSERT_EQ(s.code, 0) << s.out;
}

Shell figuresOn(const std::string& args, const std::string& outFile) {
  return shell("'" + cli::kBinary + "' figures " + args, outFile);
}

struct Drawn {
  int code;
  std::string dir, out, err;  // the sweep, its figures, the command's stderr
};

// A synthetic sweep (`options` for synthetic_sweep.py) in a fresh folder, drawn by `shearlab
// figures` into `out` (empty: the default DIR/figures). Each test draws its own: ctest runs
// every test in a process of its own, so a shared drawing would be paid twice.
Drawn drawn(const std::string& name, const std::string& options, const std::string& out) {
  Drawn d{-1, cli::scratchDir(name), "", ""};
  synthesise(d.dir, options);
  std::vector<std::string> args = {"figures", d.dir};
  if (!out.empty()) args.insert(args.end(), {"--out", d.dir + "/" + out});
  d.out = d.dir + "/" + (out.empty() ? "figures" : out);
  d.code = cli::run(args, d.dir + "/figures.err").code;
  d.err = cli::slurp(d.dir + "/figures.err");
  return d;
}

// Width and height from the IHDR chunk; {0, 0} unless the file starts with the PNG signature.
std::pair<unsigned, unsigned> pngSize(const std::string& path) {
  const std::string b = cli::slurp(path);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&b](size_t at) {
    unsigned v = 0;
    for (size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(b[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

bool noted(const json& fits, const std::string& text) {
  for (const json& n : fits["notes"])
    if (n.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

TEST(FiguresCommand, DrawsEveryFigureAndFitsTheKnownBoundaryOfASyntheticSweep) {
  SHEARLAB_REQUIRE_FIGURES_PYTHON();
  const Drawn run = drawn("figures_full", "--mu-p 0,0.01,0.1,0.3,1,10 --noise 0.01", "figs");
  ASSERT_EQ(run.code, 0) << run.err;
  for (const char* name : kFigures) {
    const std::string png = run.out + "/" + name;
    ASSERT_TRUE(fs::exists(png)) << name << "\n" << run.err;
    EXPECT_GT(fs::file_size(png), 20000u) << name << ": a real figure, not a blank";
    const auto [w, h] = pngSize(png);
    EXPECT_GE(w, 600u) << name << ": a PNG of publication size (>= 150 dpi)";
    EXPECT_GE(h, 450u) << name;
  }
  EXPECT_FALSE(fs::exists(run.dir + "/figures")) << "--out replaces the default DIR/figures";

  const json truth = json::parse(cli::slurp(run.dir + "/truth.json"));
  const json fits = json::parse(cli::slurp(run.out + "/fits.json"));
  for (const auto& [mu, jc] : truth["J_c"].items()) {
    ASSERT_TRUE(fits["J_c"].contains(mu)) << mu;
    if (jc.is_null()) {
      EXPECT_TRUE(fits["J_c"][mu].is_null()) << "mu_p = " << mu << ": not bracketed";
    } else {
      ASSERT_TRUE(fits["J_c"][mu].is_number()) << mu;
      // 1 % noise on a ratio of slope -1/2 in log J: J_c within ~4 %.
      EXPECT_NEAR(std::log(fits["J_c"][mu].get<double>() / jc.get<double>()), 0.0, 0.06) << mu;
    }
  }
  for (const auto& [mu, phiC] : truth["phi_c"].items())
    EXPECT_NEAR(fits["phi_c"][mu].get<double>(), phiC.get<double>(), 0.002) << mu;
  const json& sliding = fits["per_mu_p"]["0.3"]["L_exponent"];
  EXPECT_NEAR(sliding["viscous"]["exponent"].get<double>(), -0.5, 0.02);
  EXPECT_NEAR(sliding["sliding"]["exponent"].get<double>(), -1.0 / 3, 0.03);
  EXPECT_NEAR(fits["per_mu_p"]["0.3"]["chi_exponent"]["all"]["exponent"].get<double>(), 0.1, 0.02);
  EXPECT_NEAR(fits["per_mu_p"]["0.3"]["gamma_phi"]["all"]["exponent"].get<double>(), 0.35, 0.03);
  // The failed and the not-steady extra points are left out of the fits, and said so.
  EXPECT_EQ(fits["points"]["rows"], 56);
  EXPECT_EQ(fits["points"]["fitted"], 54);
  EXPECT_TRUE(noted(fits, "not steady")) << fits["notes"];
}

TEST(FiguresCommand, ASweepOfOneMuPGivesNotesForTheFiguresItCannotSupportAndNoCrash) {
  SHEARLAB_REQUIRE_FIGURES_PYTHON();
  const Drawn run = drawn("figures_one_mu", "--mu-p 0.3 --j 1e-2,1e-3,1e-4 --no-extras", "");
  ASSERT_EQ(run.code, 0) << run.err;
  const json fits = json::parse(cli::slurp(run.out + "/fits.json"));
  for (const char* skipped : {"phase_diagram.png skipped", "dissipation_ratio.png skipped",
                              "boyer.png skipped"})  // phi_c needs 4 J
    EXPECT_TRUE(noted(fits, skipped)) << skipped << "\n" << fits["notes"];
  EXPECT_EQ(run.err.find("Traceback"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(run.out + "/phase_diagram.png"));
  EXPECT_GT(pngSize(run.out + "/L_vs_J.png").first, 0u) << run.err;
  EXPECT_TRUE(fits["phi_c"]["0.3"].is_null());
}

TEST(FiguresCommand, BadInputIsAClearErrorWithExitTwo) {
  const std::string dir = cli::scratchDir("figures_bad");
  // No folder: the C++ side answers before any Python runs.
  const Shell missing = figuresOn("'" + dir + "/no-such-sweep'", dir + "/missing.out");
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("is not a folder"), std::string::npos) << missing.out;
  EXPECT_EQ(figuresOn("", dir + "/none.out").code, 2);
  const Shell help = figuresOn("--help", dir + "/help.out");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("SHEARLAB_PYTHON"), std::string::npos) << help.out;

  // A python that cannot run, and one without matplotlib (-S: no dist-packages).
  const Shell noPython =
      shell("SHEARLAB_PYTHON=/no/such/python3 '" + cli::kBinary + "' figures '" + dir + "'",
            dir + "/nopython.out");
  EXPECT_EQ(noPython.code, 1) << noPython.out;
  EXPECT_NE(noPython.out.find("cannot run /no/such/python3"), std::string::npos) << noPython.out;
  const std::string bare = dir + "/bare_python", table = dir + "/table";
  cli::writeFile(bare, "#!/bin/sh\nexec '" + python::interpreter() + "' -S \"$@\"\n");
  fs::permissions(bare, fs::perms::owner_all);
  fs::create_directories(table);
  cli::writeFile(table + "/sweep.csv", "point,status\n");
  const Shell noModules =
      shell("SHEARLAB_PYTHON='" + bare + "' '" + cli::kBinary + "' figures '" + table + "'",
            dir + "/nomodules.out");
  EXPECT_EQ(noModules.code, 2) << noModules.out;
  EXPECT_NE(noModules.out.find("python3-matplotlib"), std::string::npos) << noModules.out;

  // A folder without sweep.csv: answered before the slow imports.
  const Shell empty = figuresOn("'" + dir + "'", dir + "/empty.out");
  EXPECT_EQ(empty.code, 2) << empty.out;
  EXPECT_NE(empty.out.find("holds no sweep.csv"), std::string::npos) << empty.out;
}

}  // namespace
}  // namespace shearlab
