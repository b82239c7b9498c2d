// Regression references (tests/regression_case.h): the stored forces, torques, stresses and
// state of a fixed sheared scene are reproduced after set-up and after 100 steps, on one and
// two threads and across a checkpoint written to disk and read back. The file is rewritten
// only by the tool (shearlab_regression_reference --write), never by a test.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_support.h"
#include "engine/io/checkpoint.h"
#include "engine/version.h"
#include "regression_case.h"

namespace shearlab {
namespace {

using nlohmann::json;

const json& reference() {
  static const json ref = [] {
    std::ifstream f(std::string(SHEARLAB_SOURCE_DIR) + "/" + regression::kFile);
    return f ? json::parse(f) : json();
  }();
  return ref;
}

std::string differences(const json& got, const char* stage) {
  std::vector<std::string> out;
  regression::compare(got, reference().at(stage), stage, out);
  std::string text;
  for (size_t k = 0; k < out.size() && k < 20; ++k) text += out[k] + "\n";
  if (!out.empty())
    text += std::to_string(out.size()) + " differences; if the change is deliberate, run " +
            regression::kRegenerate;
  return text;
}

TEST(Regression, ReferenceFileDescribesThisScene) {
  ASSERT_FALSE(reference().is_null()) << "missing " << regression::kFile;
  EXPECT_EQ(reference().at("scene_hash"), sceneHash(regression::scene()))
      << "tests/regression_case.h changed the scene: regenerate with " << regression::kRegenerate;
  EXPECT_EQ(reference().at("tolerance"), regression::kTolerance);
  EXPECT_GE(reference().at("after_100_steps").at("sliding_contacts").get<int>(), 1)
      << "the reference must exercise sliding contacts";
}

TEST(Regression, ForcesAndStateMatchAfterSetUpAndAfter100StepsOnOneAndTwoThreads) {
  for (int threads : {1, 2}) {
    const json got = regression::compute(threads);
    EXPECT_EQ(differences(got["after_setup"], "after_setup"), "") << threads << " threads";
    EXPECT_EQ(differences(got["after_100_steps"], "after_100_steps"), "") << threads << " threads";
  }
}

TEST(Regression, ForcesAndStateMatchAcrossACheckpointFile) {
  // 50 steps, a checkpoint on disk, a fresh process-like restore on two threads, 50 more.
  const std::string path = cli::scratchDir("regression") + "/checkpoint.bin";
  Simulation first(regression::scene(), 1);
  first.finishPreparation();
  first.advance(regression::kSteps / 2);
  const Scene sc = regression::scene();
  writeCheckpoint(path, {kVersion, sceneHash(sc), sceneToJson(sc).dump(), 0, 0}, first);
  const CheckpointFile file = readCheckpoint(path);
  BinaryReader in(file.payload.data(), file.payload.size());
  auto second = Simulation::restore(sc, in, 2);
  second->advance(regression::kSteps - regression::kSteps / 2);
  EXPECT_EQ(differences(regression::record(*second), "after_100_steps"), "");
}

TEST(Regression, ComparisonCatchesChangesAboveTheTolerance) {
  // The check itself: a force off by 10x the tolerance, or one contact fewer, is reported.
  const json& want = reference().at("after_100_steps");
  json got = want;
  double scale = 0;
  for (const auto& f : want.at("fx")) scale = std::max(scale, std::abs(f.get<double>()));
  got["fx"][3] = want["fx"][3].get<double>() + 10 * regression::kTolerance * scale;
  EXPECT_NE(differences(got, "after_100_steps").find("after_100_steps/fx/3"), std::string::npos);
  got = want;
  got["fx"][3] = want["fx"][3].get<double>() + 0.1 * regression::kTolerance * scale;
  EXPECT_EQ(differences(got, "after_100_steps"), "") << "within the tolerance";
  got = want;
  got["contacts"] = want["contacts"].get<int>() - 1;
  EXPECT_NE(differences(got, "after_100_steps").find("contacts"), std::string::npos);
}

}  // namespace
}  // namespace shearlab
