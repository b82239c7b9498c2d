// Rough wall strips for the direct preparation: a thin layer of the scene's grains sedimented
// onto a flat floor, so that each wall is an amorphous, hole-free packing like the study's
// (walls cut from a sediment) at a cost independent of the gap: the layer is wall_thickness
// thick, so it settles in a few thousand steps at any N. Lattice strips slip: a regular
// corrugation lets the first layer of free disks glide in its grooves.
#pragma once
#include <vector>

#include "engine/physics/rng.h"
#include "engine/scene/scene.h"

namespace shearlab {

struct StripGrain {
  double x, y, R;  // y above the floor; the strip's rough side is its top
};

// The grains of a settled layer whose centres lie within wall_thickness of the lowest one;
// heights from the floor at 0 upward, the rough cut on top.
std::vector<StripGrain> sedimentedStrip(const Scene& scene, double Lx, Rng& rng);

}  // namespace shearlab
