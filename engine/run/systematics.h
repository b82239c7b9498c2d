// The systematic error a scene's numerical settings carry, read off the accuracy maps
// (docs/accuracy.md: J = 1e-2, 1,000 disks, one knob at a time; one map with friction,
// mu_p = 0.5, and one without): what `shearlab estimate` prints under the cost. Each map is one
// scene; elsewhere the numbers are a guide to the size of the effect, not a correction.
#pragma once
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

// One measured setting of a knob: the steady-state means at that setting.
struct MapPoint {
  double setting, mu, phi;
};

struct AccuracyMap {
  const char* scene;  // "mu_p 0.5, J 1e-2, 1,000 disks"
  const char* json;   // its table, relative to the source tree
  // Each knob's rows, finest setting first (the knob's reference).
  std::vector<MapPoint> delta;           // reference 1e-4
  std::vector<MapPoint> n;               // reference 4,000; empty: no trend resolved
  std::vector<MapPoint> dtFactor;        // reference 0.05
  double seedScatterMu, seedScatterPhi;  // the yardstick: three seeds of the scene
  const char* noTrendInN;                // what the N row showed instead, where n is empty
};

// With friction first, then without.
const std::vector<AccuracyMap>& accuracyMaps();
// The map measured at the scene's friction (with or without).
const AccuracyMap& accuracyMapFor(const Scene& s);

struct Offset {
  bool inMap = false;  // the setting lies within the measured range
  double mu = 0, phi = 0;
};

// The offset of the steady-state means at `setting` from the knob's reference, interpolated
// linearly in log(setting) between measured points; at or beyond the reference, none.
Offset offsetFromMap(const std::vector<MapPoint>& map, double setting);

// "systematic error from the accuracy map (...): Delta 0.001: phi +0.0061 ...".
std::string describeSystematics(const Scene& s);

}  // namespace shearlab
