// Presets: every shipped preset is valid; each kind of invalid preset is refused with a message
// that names the field and what is allowed; the docs list every field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/preset.h"
#include "engine/physics/simulation.h"
#include "engine/run/sweep_plan.h"
#include "engine/scene/scene_schema.h"
#include "preset_errors.h"
#include "ui/schema_command.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
const std::string kSource = SHEARLAB_SOURCE_DIR;

std::string fileError(const std::string& content) {
  const std::string path = (fs::temp_directory_path() / "shearlab_preset_test.json").string();
  std::ofstream(path) << content;
  try {
    loadPreset(path);
  } catch (const PresetError& e) {
    return e.what();
  }
  return "";
}

TEST(Presets, ShippedPresetsAreValidAndDescribed) {
  size_t count = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/presets")) {
    if (entry.path().extension() != ".json" || isSweepFile(entry.path().string())) continue;
    const Scene s = loadPreset(entry.path().string());
    EXPECT_FALSE(s.description.empty()) << entry.path();
    EXPECT_EQ(s.name, entry.path().stem().string());
    ++count;
  }
  EXPECT_GE(count, 4u);
  for (const char* name : {"demo", "frictionless", "sliding", "rolling"})
    EXPECT_TRUE(fs::exists(kSource + "/presets/" + name + ".json")) << name;
  EXPECT_EQ(loadPreset(kSource + "/presets/frictionless.json").mu_p, 0.0);
  EXPECT_EQ(loadPreset(kSource + "/presets/sliding.json").mu_p, 0.3);
  EXPECT_EQ(loadPreset(kSource + "/presets/rolling.json").mu_p, 10.0);
}

TEST(Presets, UnknownFieldSuggestsTheNearestKnownOne) {
  const std::string m = presetErrorOf(R"({"N": 100, "mu": 0.3})");
  EXPECT_NE(m.find("unknown field 'mu'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'mu_p'"), std::string::npos) << m;
  const std::string far = presetErrorOf(R"({"temperature": 3})");
  EXPECT_NE(far.find("unknown field 'temperature'"), std::string::npos) << far;
}

TEST(Presets, WrongTypeNamesTheFieldAndTheType) {
  const std::string m = presetErrorOf(R"({"N": "many"})");
  EXPECT_NE(m.find("field 'N' must be an integer in [2, 50000000], got string \"many\""),
            std::string::npos)
      << m;
  EXPECT_NE(presetErrorOf(R"({"N": 100.5})").find("field 'N' must be an integer"),
            std::string::npos);
  EXPECT_NE(presetErrorOf(R"({"mu_p": true})").find("got boolean"), std::string::npos);
  EXPECT_NE(presetErrorOf(R"({"preparation": 3})").find("one of \"sediment\", \"direct\""),
            std::string::npos);
}

TEST(Presets, BadBoundaryNamesTheFieldAndItsValues) {
  const std::string m = presetErrorOf(R"({"boundary": "periodic"})");
  EXPECT_NE(m.find("field 'boundary'"), std::string::npos) << m;
  EXPECT_NE(m.find("one of \"walls\", \"lees_edwards\""), std::string::npos) << m;
}

TEST(Presets, OutOfRangeNamesTheAllowedRange) {
  const std::string m = presetErrorOf(R"({"mu_p": -1})");
  EXPECT_NE(m.find("field 'mu_p' must be a number in [0, 100], got -1"), std::string::npos) << m;
  EXPECT_NE(presetErrorOf(R"({"J": 0})").find("field 'J' must be a number in (0, 10]"),
            std::string::npos)
      << "J = 0 is excluded";
  EXPECT_NE(presetErrorOf(R"({"size_distribution": "gaussian"})").find("got \"gaussian\""),
            std::string::npos);
}

TEST(Presets, InconsistentValuesNameBothFields) {
  const std::string m = presetErrorOf(R"({"d_min": 1.3, "d_max": 1.1})");
  EXPECT_NE(m.find("'d_min'"), std::string::npos) << m;
  EXPECT_NE(m.find("'d_max'"), std::string::npos) << m;
  EXPECT_NE(m.find("inconsistent"), std::string::npos) << m;
  EXPECT_NE(presetErrorOf(R"({"strain": 0.05, "sample_every": 0.05})").find("'sample_every'"),
            std::string::npos);
}

TEST(Presets, SceneThatCannotBuildWallsIsRefusedBeforeAnyWork) {
  const std::string m = presetErrorOf(R"({"N": 10})");
  EXPECT_NE(m.find("cannot build rough walls"), std::string::npos) << m;
  EXPECT_NE(m.find("'N'"), std::string::npos) << m;
  EXPECT_NE(presetErrorOf(R"({"N": 2})").find("cannot build rough walls"), std::string::npos);
  EXPECT_NE(presetErrorOf(R"({"N": 40, "Lx": 40})").find("gap of only"), std::string::npos);
}

TEST(Presets, SeveralProblemsAreReportedTogether) {
  const std::string m = presetErrorOf(R"({"mu_p": -1, "J": "fast", "colour": 1})");
  EXPECT_NE(m.find("3 problems"), std::string::npos) << m;
}

TEST(Presets, UnparseableJsonGivesLineAndColumn) {
  const std::string m = fileError("{\"N\": 100,\n  \"mu_p\": 0.3\n  \"J\": 0.1}");
  EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("line 3, column"), std::string::npos) << m;
  EXPECT_NE(fileError(R"({"J": 1e400})").find("not a usable JSON number"), std::string::npos);
  EXPECT_NE(fileError("[1, 2]").find("must be a JSON object"), std::string::npos);
}

TEST(Presets, OverridesAreValidatedLikeTheFile) {
  Scene s = loadPreset(kSource + "/presets/demo.json");
  applyOverride(s, "mu_p=0.25");
  EXPECT_EQ(s.mu_p, 0.25);
  applyOverride(s, "preparation=direct");  // a bare word is a string
  EXPECT_EQ(s.preparation, Preparation::Direct);
  EXPECT_EQ(s.name, "demo");
  EXPECT_THROW(applyOverride(s, "mu_p=abc"), PresetError);
  EXPECT_THROW(applyOverride(s, "J=nan"), PresetError);
  EXPECT_THROW(applyOverride(s, "strain"), PresetError);
  EXPECT_THROW(applyOverride(s, "muu=1"), PresetError);
}

// Fields that only make sense together are checked together, in whatever order they come
// (a sweep point's fields come sorted: density before integrator).
TEST(Presets, OverridesTogetherAreCheckedTogether) {
  Scene s = loadPreset(kSource + "/presets/demo.json");
  EXPECT_THROW(applyOverride(s, "density=10"), PresetError) << "density alone, overdamped";
  applyOverrides(s, {"density=10", "integrator=inertial"});
  EXPECT_EQ(s.integrator, IntegratorKind::Inertial);
  EXPECT_EQ(s.density, 10);
  applyOverrides(s, {"mu_p=0.2", "mu_p=0.4"});
  EXPECT_EQ(s.mu_p, 0.4) << "the later assignment wins";
  try {
    applyOverrides(s, {"N=500", "J=-1"});
    ADD_FAILURE() << "J = -1 was accepted";
  } catch (const PresetError& e) {
    EXPECT_NE(std::string(e.what()).find("'J'"), std::string::npos) << e.what();
  }
}

TEST(Presets, HashFollowsPhysicsNotDescriptions) {
  Scene a = loadPreset(kSource + "/presets/demo.json");
  Scene b = a;
  b.description = "another description";
  b.checkpoint_seconds = 12;
  EXPECT_EQ(sceneHash(a), sceneHash(b));
  b.mu_p += 0.01;
  EXPECT_NE(sceneHash(a), sceneHash(b));
  // Resolved JSON reads back to the same scene.
  nlohmann::json j = sceneToJson(a);
  j.erase("name");
  EXPECT_EQ(sceneHash(sceneFromJson(j, "roundtrip")), sceneHash(a));
}

TEST(Presets, DocsListEveryFieldWithItsRange) {
  std::ifstream f(kSource + "/docs/presets.md");
  ASSERT_TRUE(f) << "docs/presets.md is missing";
  std::stringstream doc;
  doc << f.rdbuf();
  EXPECT_NE(doc.str().find(schemaMarkdown()), std::string::npos)
      << "docs/presets.md is out of date: regenerate its table with `shearlab schema --markdown`";
}

TEST(Presets, FrictionlessSceneHasNoTangentialState) {
  Scene s;
  s.N = 100;
  s.mu_p = 0;
  s.preparation = Preparation::Direct;
  s.strain = 0.5;
  Simulation sim(s);
  sim.finishPreparation();
  sim.advance(10);
  EXPECT_TRUE(sim.neighbors().xi.empty());
  s.mu_p = 0.4;
  Simulation frictional(s);
  frictional.finishPreparation();
  EXPECT_EQ(frictional.neighbors().xi.size(), frictional.neighbors().pairCount());
}

}  // namespace
}  // namespace shearlab
