// `shearlab plot`: a run's time series as a PNG of the asked size, not blank, with the steady
// window shaded; bad input exits 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/io/observable_log.h"
#include "render/plot.h"
#include "render/png_io.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

int shearlab(const std::string& args) {
  const int status =
      std::system((std::string(SHEARLAB_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class Plot : public ::testing::Test {
 protected:
  // A run folder with a made-up log of 3 strains and a summary whose window is [1, 2].
  void SetUp() override {
    // One folder per test process: ctest runs the tests of this fixture in parallel.
    dir_ =
        fs::temp_directory_path() / "shearlab_render_tests" / ("plot_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
    ObservableLog log = ObservableLog::create(run("observables.jsonl"),
                                              {{"scene", "made_up"}, {"parameters", {{"N", 100}}}});
    for (int k = 0; k <= 60; ++k) {
      Sample s;
      s.step = 100 * k;
      s.strain = 0.05 * k;
      s.mu = 0.5 + 0.1 * std::sin(s.strain * 5);
      s.phi = 0.8 - 0.01 * std::cos(s.strain * 3);
      s.J = 0.01 * (1 + 0.2 * std::sin(s.strain * 7));
      s.chi = 0.3 + 0.05 * std::sin(s.strain);
      s.L = 1 + 0.3 * std::sin(s.strain * 2);
      s.Dt_visc = 0.3, s.Dt_slid = 0.15 + 0.01 * std::sin(s.strain), s.Dt_roll = 0.05;
      log.write(s);
    }
    const nlohmann::json summary = {
        {"steady_state", {{"start_strain", 1.0}, {"end_strain", 2.0}, {"reached", true}}},
        {"mu", {{"mean", 0.5}, {"error", 0.01}}},
        {"Dt_visc", {{"mean", 0.3}, {"error", 0.01}}}};
    std::ofstream(run("summary.json")) << summary.dump(2);
  }
  std::string run(const char* name = "") const { return (dir_ / "run" / name).string(); }
  fs::path dir_;
};

TEST_F(Plot, WritesAPictureOfTheAskedSizeWithTheWindowShaded) {
  const std::string out = (dir_ / "p.png").string();
  ASSERT_EQ(shearlab("plot '" + run() + "' --out '" + out + "' --size 640x800"), 0);
  const RgbaImage image = readPng(out);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 800);
  std::set<uint32_t> colours;
  size_t ink = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgba c = image.at(x, y);
      colours.insert(c.packed());
      ink += c.r < 128 && c.g < 128;
    }
  EXPECT_GT(colours.size(), 20u) << "lines, text, shading and marks in several colours";
  EXPECT_GT(ink, 2000u) << "the picture is blank";
  // The window [1, 2] of strains [0, 3] is shaded (light blue) in the middle third of a panel,
  // not before it.
  auto blueish = [&](int x, int y) {
    const Rgba c = image.at(x, y);
    return c.b > c.r + 20 && c.b > 200;
  };
  int shaded = 0, before = 0;
  for (int y = 100; y < 700; y += 7) {
    shaded += blueish(image.width / 2, y);
    before += blueish(image.width / 5, y);
  }
  EXPECT_GT(shaded, 40) << "steady window not shaded";
  EXPECT_LT(before, shaded / 4) << "shading outside the window";
}

TEST_F(Plot, DefaultsToPlotPngInTheRunFolder) {
  ASSERT_EQ(shearlab("plot '" + run() + "'"), 0);
  const RgbaImage image = readPng(run("plot.png"));
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 1500);
}

// Text ink (dark grey) in the top band, where the title is.
size_t titleInk(const RgbaImage& image) {
  size_t ink = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < image.width; ++x) ink += image.at(x, y).r < 100;
  return ink;
}

TEST_F(Plot, WritesGreekWithTheFontAndAsciiWithoutIt) {
  const std::string greek = (dir_ / "greek.png").string(), ascii = (dir_ / "ascii.png").string();
  ASSERT_EQ(shearlab("plot '" + run() + "' --out '" + greek + "' --size 640x800"), 0);
  // The fallback: the loader pointed at a missing file (SHEARLAB_FONT) still draws the plot.
  const std::string command = "SHEARLAB_FONT=/nonexistent/no-font.ttf " +
                              std::string(SHEARLAB_BINARY) + " plot '" + run() + "' --out '" +
                              ascii + "' --size 640x800 > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  const RgbaImage a = readPng(greek), b = readPng(ascii);
  ASSERT_EQ(a.width, 640);
  ASSERT_EQ(b.width, 640);
  EXPECT_GT(titleInk(a), 100u);
  EXPECT_GT(titleInk(b), 100u) << "the fallback font drew no title";
  EXPECT_NE(a.pixels, b.pixels) << "the two fonts gave the same picture";
  EXPECT_EQ(withSymbols("{mu}", plotGlyphs()),
            trueTypeFontUsable(shearlabFontPath()) ? "\u03BC" : "mu");
}

TEST_F(Plot, WorksWithoutASummaryAndRefusesBadInput) {
  fs::remove(run("summary.json"));
  EXPECT_EQ(shearlab("plot '" + run() + "' --out '" + (dir_ / "n.png").string() + "'"), 0);
  EXPECT_TRUE(fs::exists(dir_ / "n.png"));
  EXPECT_EQ(shearlab("plot '" + (dir_ / "missing").string() + "'"), 2);
  EXPECT_EQ(shearlab("plot '" + run() + "' --size 100x100"), 2);
  EXPECT_EQ(shearlab("plot '" + run() + "' --out '" + (dir_ / "no/such/x.png").string() + "'"), 2);
  EXPECT_EQ(shearlab("plot"), 2);
  EXPECT_EQ(shearlab("plot --help"), 0);
  EXPECT_THROW(drawPlot(PlotSpec{}), std::invalid_argument);
}

}  // namespace
}  // namespace shearlab
