// shearlab_regression_reference: computes the regression reference (tests/regression_case.h)
// and compares it with the stored file, or rewrites the file on purpose:
//   shearlab_regression_reference                 compare with tests/data/... (exit 1 if off)
//   shearlab_regression_reference --write PATH    rewrite PATH after a deliberate change
// Tests never write the file; regenerating is a decision, recorded in the commit.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "engine/version.h"
#include "regression_case.h"

namespace {

int usage() {
  std::fprintf(stderr, "usage: shearlab_regression_reference [--write PATH | --check PATH]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace shearlab;
  using nlohmann::json;
  std::string mode = "--check", path = SHEARLAB_SOURCE_DIR "/" + std::string(regression::kFile);
  if (argc == 3) mode = argv[1], path = argv[2];
  if (argc == 2 || argc > 3 || (mode != "--write" && mode != "--check")) return usage();

  json ref;
  ref["description"] =
      "Regression reference: forces, torques, stresses and state of a fixed sheared frictional "
      "scene after set-up and after 100 steps (tests/regression_case.h). Compared by "
      "tests/test_regression.cc at a relative tolerance per group of numbers.";
  ref["regenerate"] = regression::kRegenerate;
  ref["tolerance"] = regression::kTolerance;
  ref["written_by"] = std::string("shearlab ") + kVersion;
  ref["scene"] = sceneToJson(regression::scene());
  ref["scene_hash"] = sceneHash(regression::scene());
  const json computed = regression::compute(1);
  ref["after_setup"] = computed["after_setup"];
  ref["after_100_steps"] = computed["after_100_steps"];

  if (mode == "--write") {
    std::ofstream f(path);
    f << ref.dump(1) << "\n";
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
    std::printf("wrote %s\n", path.c_str());
    return 0;
  }
  std::ifstream f(path);
  if (!f) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    return 1;
  }
  const json stored = json::parse(f);
  std::vector<std::string> diffs;
  for (const char* stage : {"after_setup", "after_100_steps"})
    regression::compare(ref[stage], stored.at(stage), stage, diffs);
  for (const auto& d : diffs) std::printf("%s\n", d.c_str());
  std::printf("%zu differences beyond %g\n", diffs.size(), regression::kTolerance);
  return diffs.empty() ? 0 : 1;
}
