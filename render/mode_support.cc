#include "mode_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shearlab {

double meanFreeDiameter(const Snapshot& s) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < s.size(); ++i)
    if (!isWall(s, i)) sum += 2 * s.R[i], ++n;
  return n > 0 && sum > 0 ? sum / n : 1.0;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, size_t(q * (values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

double niceCeil(double v) {
  if (!(v > 0) || !std::isfinite(v)) return 1;
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * decade >= v * (1 - 1e-12)) return m * decade;
  return 10 * decade;
}

double colorRange(const ColorModeOptions& o, const std::vector<double>& magnitudes) {
  if (o.range > 0) return o.range;
  return niceCeil(quantile(magnitudes, 0.95));
}

bool isSheared(const Snapshot& s) {
  return s.gammaDot != 0;
}
double rateScale(const Snapshot& s) {
  return isSheared(s) ? std::abs(s.gammaDot) : 1.0;
}

std::vector<Rgba> kindColors(const Snapshot& s, Rgba freeColor) {
  std::vector<Rgba> c(s.size());
  for (size_t i = 0; i < s.size(); ++i) c[i] = isWall(s, i) ? palette::kWall : freeColor;
  return c;
}

LegendEntry wallEntry() {
  return {LegendEntry::Swatch::Disk, palette::kWall, "wall grains"};
}

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace shearlab
