#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "render/png_io.h"

namespace shearlab {
namespace {

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "shearlab_render_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(PngIo, RoundTripKeepsSizeAndEveryPixel) {
  RgbaImage image(37, 23);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.set(x, y, {uint8_t(7 * x), uint8_t(11 * y), uint8_t(x * y), uint8_t(255 - x)});
  const std::string path = tempPath("roundtrip.png");
  writePng(path, image);
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
  const RgbaImage back = readPng(path);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 23);
  EXPECT_EQ(back.pixels, image.pixels);
}

TEST(PngIo, ErrorsNameTheFile) {
  const std::string notPng = tempPath("not_a_png.png");
  std::ofstream(notPng) << "hello";
  try {
    readPng(notPng);
    FAIL() << "readPng accepted a text file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(notPng), std::string::npos) << e.what();
  }
  EXPECT_THROW(writePng("/nonexistent-folder/x.png", RgbaImage(4, 4)), std::runtime_error);
  EXPECT_THROW(writePng(tempPath("empty.png"), RgbaImage()), std::runtime_error);
}

}  // namespace
}  // namespace shearlab
