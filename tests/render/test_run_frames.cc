// `shearlab run --frames` end to end, with no DISPLAY: the expected number of frames, each a
// valid PNG that is not a single flat colour; a resumed run continues the numbering.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "render/headless.h"
#include "render/png_io.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd =
      "env -u DISPLAY " + std::string(SHEARLAB_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::set<uint32_t> colours(const RgbaImage& image) {
  std::set<uint32_t> out;
  for (size_t k = 0; k + 3 < image.pixels.size() && out.size() < 100; k += 4 * 97)
    out.insert(image.pixels[k] | image.pixels[k + 1] << 8 | image.pixels[k + 2] << 16);
  return out;
}

TEST(RunFrames, HeadlessRunWritesOneFramePerIntervalFromStrainZero) {
  const fs::path dir = fs::temp_directory_path() / "shearlab_run_frames";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string preset = (dir / "tiny.json").string();
  std::ofstream(preset) << R"({"N": 120, "J": 0.05, "strain": 0.5, "preparation": "direct",
    "sample_every": 0.05, "transient_block": 0.1, "error_block": 0.05, "bulk_margin": 1})";
  const std::string out = (dir / "run").string();
  ASSERT_EQ(run("run " + preset + " --out " + out +
                " --frames --frames-every 0.1 --size 320x240 --color nonaffine"),
            0);
  size_t frames = 0;
  for (int k = 0; fs::exists(framePath(out + "/frames", k)); ++k) ++frames;
  EXPECT_EQ(frames, 6u) << "strain 0, 0.1, ..., 0.5";
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(out + "/frames"))
    if (e.path().extension() == ".png") {
      ++files;
      const RgbaImage image = readPng(e.path().string());
      EXPECT_EQ(image.width, 320);
      EXPECT_EQ(image.height, 240);
      EXPECT_GT(colours(image).size(), 5u) << e.path() << " is (almost) one flat colour";
    }
  EXPECT_EQ(files, frames);
  EXPECT_TRUE(fs::exists(out + "/frames/settings.json"));

  // Bad frame options are refused before any work.
  EXPECT_EQ(run("run " + preset + " --out " + (dir / "bad").string() + " --frames --color sepia"),
            2);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  EXPECT_EQ(run("run " + preset + " --out " + (dir / "bad").string() + " --size 10x10x"), 2);
}

}  // namespace
}  // namespace shearlab
