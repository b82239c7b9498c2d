// A synthetic sheared state for the benchmark: N polydisperse disks (diameters 0.8 to 1.2 D)
// at random positions with area fraction ~0.8 between two wall rows, contacts where disks
// overlap (about 1.6 per disk), random velocities and spins about the affine flow.
#pragma once
#include "engine/run/snapshot.h"

namespace shearlab::bench {

Snapshot syntheticSnapshot(int N, unsigned seed = 1);

}  // namespace shearlab::bench
