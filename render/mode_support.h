// Pieces the built-in colour modes share: the palette of the static parts, the length scale,
// automatic colour-bar ranges and the wording of the gamma_dot = 0 case.
#pragma once
#include <string>
#include <vector>

#include "color_mode.h"

namespace shearlab::palette {
constexpr Rgba kWall = Rgba::hex(0x8c8c8c);     // wall grains, every mode
constexpr Rgba kNeutral = Rgba::hex(0xebebeb);  // free disks that carry no colour
constexpr Rgba kSliding = Rgba::hex(0xd55e00);  // Okabe-Ito vermillion
constexpr Rgba kRolling = Rgba::hex(0x0072b2);  // Okabe-Ito blue: safe against vermillion
constexpr Rgba kPlain = Rgba::hex(0x9dc3e6);    // plain mode
constexpr Rgba kArrow = Rgba::hex(0x000000, 230);
constexpr Rgba kBond = Rgba::hex(0x303030);  // contacts that hold a cluster together
}  // namespace shearlab::palette

namespace shearlab {

inline bool isWall(const Snapshot& s, size_t i) {
  return s.kind[i] != 0;
}

// Mean diameter of the free disks (1 in shearlab's units; measured so any snapshot works).
double meanFreeDiameter(const Snapshot& s);
// The q-quantile (0..1) of `values` (empty: 0).
double quantile(std::vector<double> values, double q);
// Smallest of 1, 2, 2.5, 5 x 10^k that is >= v (v <= 0: 1), so automatic ranges move in steps.
double niceCeil(double v);
// The colour-bar top: the user's range if given, else niceCeil of the 95th percentile.
double colorRange(const ColorModeOptions& o, const std::vector<double>& magnitudes);
// The rate that makes velocities dimensionless; 1 when gamma_dot is 0 (preparation).
double rateScale(const Snapshot& s);
bool isSheared(const Snapshot& s);
// Disks coloured by kind only: walls grey, free disks `freeColor`.
std::vector<Rgba> kindColors(const Snapshot& s, Rgba freeColor);
LegendEntry wallEntry();
// "12.3", "0.0452", "1.5e+04": three significant digits, no trailing zeros.
std::string formatNumber(double v);

}  // namespace shearlab
