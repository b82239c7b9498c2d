// The fixed scene of the golden images: ~150 polydisperse disks between two rough walls,
// sheared, with sliding and rolling contacts and a disk across the periodic seam. Built from a
// fixed integer RNG, so it is the same on every platform.
#pragma once
#include <string>
#include <vector>

#include "engine/run/snapshot.h"
#include "render/image.h"

namespace shearlab::testing {

constexpr int kGoldenWidth = 384, kGoldenHeight = 384;

// sheared = false: the preparation (gamma_dot = 0, no sample yet).
Snapshot goldenSnapshot(bool sheared = true);

struct GoldenCase {
  std::string file;  // under tests/render/data/
  std::string mode;
  bool arrows = false;
  bool sheared = true;
  // Drawn without the TrueType font: the ASCII fallback (mu, phi, gamma_dot).
  bool ascii = false;
};
std::vector<GoldenCase> goldenCases();

// A font path that does not exist: what the ASCII cases draw with.
constexpr const char* kMissingFont = "/nonexistent/shearlab-no-font.ttf";

RgbaImage renderGolden(const GoldenCase& c);

}  // namespace shearlab::testing
