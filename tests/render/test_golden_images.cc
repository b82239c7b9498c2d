// Golden images: one fixed scene per colour mode, compared with tests/render/data/*.png.
//
// llvmpipe's output can change slightly between Mesa versions (rasterisation rules, float
// rounding at antialiased edges), so the comparison has a tolerance: a pixel matches when each
// of r, g, b is within kChannelTolerance, and at most kMismatchFraction of the pixels may fail.
// A real change (a colour, the layout, one word of a legend: ~0.2%) moves more pixels than that.
// Regenerate deliberately with: BUILD/tests/render/shearlab_render_goldens tests/render/data
#include <gtest/gtest.h>

#include <filesystem>

#include "golden_scene.h"
#include "render/png_io.h"
#include "render_fixture.h"

namespace shearlab::testing {
namespace {

constexpr int kChannelTolerance = 24;
constexpr double kMismatchFraction = 0.001;

class GoldenImage : public ::testing::TestWithParam<GoldenCase> {};

}  // namespace

void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.file;
}

namespace {

TEST_P(GoldenImage, MatchesTheStoredImage) {
  const GoldenCase& c = GetParam();
  const std::string goldenPath = std::string(SHEARLAB_GOLDEN_DIR) + "/" + c.file;
  ASSERT_TRUE(std::filesystem::exists(goldenPath))
      << goldenPath << " is missing: regenerate with shearlab_render_goldens tests/render/data";
  if (!c.ascii) {
    ASSERT_TRUE(trueTypeFontUsable(shearlabFontPath()))
        << "the golden images are drawn with " << shearlabFontPath()
        << ", which cannot be read: install fonts-dejavu-core (or unset SHEARLAB_FONT)";
  }
  const RgbaImage golden = readPng(goldenPath);
  const RgbaImage actual = renderGolden(c);
  ASSERT_EQ(actual.width, golden.width);
  ASSERT_EQ(actual.height, golden.height);

  RgbaImage diff(actual.width, actual.height);
  size_t mismatched = 0;
  for (int y = 0; y < actual.height; ++y)
    for (int x = 0; x < actual.width; ++x) {
      const int d = colorDistance(actual.at(x, y), golden.at(x, y));
      const bool bad = d > kChannelTolerance;
      mismatched += bad;
      diff.set(
          x, y,
          bad ? Rgba{255, 0, 0, 255} : Rgba{uint8_t(255 - 4 * std::min(d, 60)), 255, 255, 255});
    }
  const double fraction = double(mismatched) / (double(actual.width) * actual.height);
  const std::string stem =
      std::string(SHEARLAB_GOLDEN_FAILURES) + "/" + std::filesystem::path(c.file).stem().string();
  if (fraction > kMismatchFraction) {
    // For a person to look at; the golden itself is never touched.
    std::filesystem::create_directories(SHEARLAB_GOLDEN_FAILURES);
    writePng(stem + ".actual.png", actual);
    writePng(stem + ".diff.png", diff);
  }
  EXPECT_LE(fraction, kMismatchFraction)
      << mismatched << " pixels differ by more than " << kChannelTolerance << " in " << c.file
      << "; see " << stem << ".actual.png and .diff.png (red: pixels out of tolerance)";
}

INSTANTIATE_TEST_SUITE_P(EveryMode, GoldenImage, ::testing::ValuesIn(goldenCases()),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) {
                           std::string name =
                               std::filesystem::path(info.param.file).stem().string();
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(GoldenScene, IsTheSameEveryTime) {
  const Snapshot a = goldenSnapshot(), b = goldenSnapshot();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.contacts.size(), b.contacts.size());
  size_t sliding = 0;
  for (const auto& c : a.contacts) sliding += c.sliding;
  EXPECT_GT(sliding, 10u);
  EXPECT_GT(a.contacts.size() - sliding, 10u);
}

}  // namespace
}  // namespace shearlab::testing
