#include "engine/run/systematics.h"

#include <cmath>
#include <cstdio>

namespace shearlab {
namespace {

// tools/accuracy_map.py's tables of `shearlab sweep presets/sweep-accuracy-quick.json` and
// `... sweep-accuracy-frictionless.json` (their accuracy.json files; tests/test_estimate.cc
// checks they agree).
const std::vector<AccuracyMap> kMaps = {
    {"mu_p 0.5, J 1e-2, 1,000 disks",
     "docs/images/accuracy-quick/accuracy.json",
     {{1e-4, 0.7032865583, 0.7189440359},
      {3e-4, 0.716584352, 0.7222353655},
      {1e-3, 0.7298539213, 0.7250123913},
      {3e-3, 0.6190128006, 0.7302212828},
      {1e-2, 0.6540587283, 0.7478255898}},
     {{4000, 0.753917592, 0.7227050347},
      {1000, 0.7298539213, 0.7250123913},
      {250, 0.6581054466, 0.7282455202}},
     // Means over seeds 7, 8 and 9 at each dt_factor (the row's points are paired by seed).
     {{0.05, 0.7243230619666666, 0.7230411176666666},
      {0.1, 0.7367710855333334, 0.7245695866333333},
      {0.2, 0.7256411922666667, 0.7252517190000001},
      {0.3, 0.7029112686, 0.7224125238666667}},
     0.031,  // seeds 7 to 11 at the defaults
     0.0012,
     ""},
    {"mu_p 0, J 1e-2, 1,000 disks",
     "docs/images/accuracy-frictionless/accuracy.json",
     {{1e-4, 0.394581196, 0.7958022517},
      {3e-4, 0.3806413828, 0.7952044842},
      {1e-3, 0.383870598, 0.7967192713},
      {3e-3, 0.3705905276, 0.8017526825},
      {1e-2, 0.3332631222, 0.8172826694}},
     {},  // 250 to 16,000 disks: phi 0.7958, 0.7967, 0.7993, 0.7922, mu within 0.11: no trend
     {{0.05, 0.3389485726, 0.7987315913},
      {0.1, 0.383870598, 0.7967192713},
      {0.2, 0.3868281979, 0.7956045449},
      {0.3, 0.3343860729, 0.795017143}},
     0.04,
     0.0004,
     "no trend resolved (250 to 16,000 disks: phi within 0.0071, not monotonic)"}};
std::string signedNumber(double v, const char* format) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return (v >= 0 ? "+" : "") + std::string(buf);
}

}  // namespace

const std::vector<AccuracyMap>& accuracyMaps() {
  return kMaps;
}

const AccuracyMap& accuracyMapFor(const Scene& s) {
  return s.mu_p > 0 ? kMaps[0] : kMaps[1];
}

Offset offsetFromMap(const std::vector<MapPoint>& map, double setting) {
  Offset o;
  if (map.empty()) return o;  // no row: nothing measured
  const MapPoint& ref = map.front();
  const bool increasing = map.back().setting > ref.setting;  // away from the reference
  const auto beyond = [&](double a, double b) { return increasing ? a > b : a < b; };
  if (!beyond(setting, ref.setting)) return o.inMap = true, o;  // the reference or finer
  for (size_t k = 1; k < map.size(); ++k) {
    const MapPoint &a = map[k - 1], &b = map[k];
    if (beyond(setting, b.setting)) continue;
    const double t = std::log(setting / a.setting) / std::log(b.setting / a.setting);
    o.inMap = true;
    o.mu = a.mu + t * (b.mu - a.mu) - ref.mu;
    o.phi = a.phi + t * (b.phi - a.phi) - ref.phi;
    return o;
  }
  return o;  // beyond the coarsest measured setting
}

std::string describeSystematics(const Scene& s) {
  const AccuracyMap& map = accuracyMapFor(s);
  std::string m = std::string("systematic error from the accuracy map (") + map.scene +
                  "; docs/accuracy.md; seed scatter";
  char buf[160];
  std::snprintf(buf, sizeof buf, " mu %.2f, phi %.4f): ", map.seedScatterMu, map.seedScatterPhi);
  m += buf;
  const Offset d = offsetFromMap(map.delta, s.Delta);
  if (!d.inMap)
    std::snprintf(buf, sizeof buf, "Delta %g: beyond the map (1e-4 to 1e-2)", s.Delta);
  else
    std::snprintf(buf, sizeof buf, "Delta %g: phi %s, mu %s against Delta = 1e-4", s.Delta,
                  signedNumber(d.phi, "%.4f").c_str(), signedNumber(d.mu, "%.3f").c_str());
  m += buf;
  const Offset n = map.n.empty() ? Offset{} : offsetFromMap(map.n, double(s.N));
  if (map.n.empty())
    std::snprintf(buf, sizeof buf, "; N %lld: %s", (long long)s.N, map.noTrendInN);
  else if (!n.inMap)
    std::snprintf(buf, sizeof buf, "; N %lld: below the map (250 to 4,000)", (long long)s.N);
  else
    std::snprintf(buf, sizeof buf, "; N %lld: phi %s, mu %s against 4,000 disks", (long long)s.N,
                  signedNumber(n.phi, "%.4f").c_str(), signedNumber(n.mu, "%.3f").c_str());
  m += buf;
  const Offset t = offsetFromMap(map.dtFactor, s.dt_factor);
  if (s.adaptive_dt)
    std::snprintf(buf, sizeof buf,
                  "; adaptive step (dt_factor %g the longest): see docs/accuracy.md \"The "
                  "adaptive step\"",
                  s.dt_factor);
  else if (s.inertial())
    std::snprintf(buf, sizeof buf,
                  "; dt_factor %g (inertial): not in the map, see docs/accuracy.md \"With "
                  "inertia\"",
                  s.dt_factor);
  else if (s.implicit())
    std::snprintf(buf, sizeof buf,
                  "; dt_factor %g (implicit): see docs/accuracy.md \"The implicit step\"",
                  s.dt_factor);
  else if (t.inMap && s.dt_factor >= map.dtFactor.front().setting)
    // mu's row stays within the seed scatter: only phi's trend is resolved.
    std::snprintf(buf, sizeof buf, "; dt_factor %g: phi %s against dt_factor 0.05 (mu: no trend)",
                  s.dt_factor, signedNumber(t.phi, "%.4f").c_str());
  else
    std::snprintf(buf, sizeof buf, "; dt_factor %g: beyond the map (0.05 to 0.3)", s.dt_factor);
  m += buf;
  return m;
}

}  // namespace shearlab
