// The systematic error a scene's numerical settings carry, read off the accuracy map
// (docs/accuracy.md: mu_p = 0.5, J = 1e-2, 1,000 disks, one knob at a time): what
// `shearlab estimate` prints under the cost. The map is one scene; elsewhere the numbers are
// a guide to the size of the effect, not a correction.
#pragma once
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

// One measured setting of a knob: the steady-state means at that setting.
struct MapPoint {
  double setting, mu, phi;
};

// The map's rows, finest setting first (the reference of each knob).
const std::vector<MapPoint>& accuracyMapDelta();  // Delta, reference 1e-4
const std::vector<MapPoint>& accuracyMapN();      // N, reference 4,000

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
