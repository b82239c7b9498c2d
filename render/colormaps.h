// Continuous colour maps for the colour bars: viridis (perceptually uniform, sequential) and
// Moreland's cool-warm (diverging, with a light grey centre so zero still reads as a disk).
#pragma once
#include "rgba.h"

namespace shearlab {

enum class Colormap { Viridis, CoolWarm };

// t in [0, 1] (clamped; NaN gives the low end).
Rgba sampleColormap(Colormap map, double t);
const char* colormapName(Colormap map);

}  // namespace shearlab
