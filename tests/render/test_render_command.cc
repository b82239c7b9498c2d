// `shearlab render`: exit codes and the picture it writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "engine/io/xyz.h"
#include "golden_scene.h"
#include "render/png_io.h"
#include "tests/python_support.h"
#include "ui/render_command.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

class RenderCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: ctest runs the tests of this fixture in parallel.
    dir_ = fs::temp_directory_path() / "shearlab_render_tests" /
           ("command_" + std::to_string(getpid()));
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

// A state re-written by ASE, its columns reordered, velocities dropped and a column added (as
// users' scripts and OVITO do), still renders and keeps every grain's kind and place.
TEST_F(RenderCommand, DrawsAStateRewrittenByAse) {
  SHEARLAB_REQUIRE_PYTHON_MODULE("ase");
  const auto py =
      python::run(R"(
import sys
import numpy as np
import ase.io
a = ase.io.read(sys.argv[1])
a.new_array("extra", np.arange(len(a), dtype=float))
ase.io.write(sys.argv[2], a, format="extxyz",
             columns=["symbols", "extra", "kind", "positions", "id", "radius", "theta"])
)",
                  dir_.string(), "'" + path("final.xyz") + "' '" + path("ase.xyz") + "'");
  ASSERT_EQ(py.code, 0) << py.out;
  const Snapshot original = readExtendedXyz(path("final.xyz"));
  const Snapshot rewritten = readExtendedXyz(path("ase.xyz"));
  ASSERT_EQ(rewritten.size(), original.size());
  for (size_t i = 0; i < original.size(); ++i) {
    EXPECT_EQ(rewritten.kind[i], original.kind[i]) << i;
    EXPECT_NEAR(rewritten.x[i], original.x[i], 1e-6) << i;
    EXPECT_NEAR(rewritten.R[i], original.R[i], 1e-6) << i;
  }
  fs::copy_file(path("final.contacts"), path("ase.contacts"));
  ASSERT_EQ(renderCommand({path("ase.xyz"), "--out", path("ase.png"), "--size", "96x80"}), 0);
  const RgbaImage image = readPng(path("ase.png"));
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 80);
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
