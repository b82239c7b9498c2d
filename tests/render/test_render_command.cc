// `shearlab render`: exit codes and the picture it writes.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/io/xyz.h"
#include "golden_scene.h"
#include "render/png_io.h"
#include "ui/render_command.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

class RenderCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "shearlab_render_tests" / "command";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const Snapshot s = testing::goldenSnapshot();
    writeExtendedXyz(path("final.xyz"), s);
    writeContacts(path("final.contacts"), s);
  }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(RenderCommand, WritesThePicture) {
  ASSERT_EQ(renderCommand({path("final.xyz"), "--out", path("f.png"), "--size", "200x160",
                           "--color", "clusters"}),
            0);
  const RgbaImage image = readPng(path("f.png"));
  EXPECT_EQ(image.width, 200);
  EXPECT_EQ(image.height, 160);
}

TEST_F(RenderCommand, WorksWithoutTheContactsFile) {
  fs::remove(path("final.contacts"));
  EXPECT_EQ(renderCommand({path("final.xyz"), "--out", path("g.png"), "--size", "64x64"}), 0);
  EXPECT_TRUE(fs::exists(path("g.png")));
}

TEST_F(RenderCommand, BadInputExitsWithTwoAndWritesNothing) {
  const std::string xyz = path("final.xyz"), out = path("bad.png");
  EXPECT_EQ(renderCommand({}), 2);
  EXPECT_EQ(renderCommand({xyz}), 2);  // no --out
  EXPECT_EQ(renderCommand({xyz, "--out", out, "--color", "sparkles"}), 2);
  EXPECT_EQ(renderCommand({xyz, "--out", out, "--size", "big"}), 2);
  EXPECT_EQ(renderCommand({xyz, "--out", out, "--range", "-1"}), 2);
  EXPECT_EQ(renderCommand({xyz, "--out", out, "--frobnicate"}), 2);
  EXPECT_EQ(renderCommand({path("missing.xyz"), "--out", out}), 2);
  EXPECT_EQ(renderCommand({xyz, "--out", path("no/such/folder/x.png")}), 2);
  EXPECT_EQ(renderCommand({xyz, "--out", out, "--contacts", path("missing.contacts")}), 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace shearlab
