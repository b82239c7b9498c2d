#include "steady_state.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace shearlab {
namespace {

struct MeanError {
  double mean, error;
};

// Mean of values[b, e) and its standard error from `sub` equal sub-blocks.
MeanError blockMean(const std::vector<double>& v, size_t b, size_t e, size_t sub) {
  const size_t n = e - b;
  double mean = 0;
  for (size_t k = b; k < e; ++k) mean += v[k];
  mean /= static_cast<double>(n);
  if (n < sub) sub = n;
  std::vector<double> means;
  for (size_t q = 0; q < sub; ++q) {
    const size_t lo = b + q * n / sub, hi = b + (q + 1) * n / sub;
    double m = 0;
    for (size_t k = lo; k < hi; ++k) m += v[k];
    means.push_back(m / static_cast<double>(hi - lo));
  }
  double var = 0;
  for (double m : means) var += (m - mean) * (m - mean);
  const double error = sub > 1 ? std::sqrt(var / (sub - 1) / sub) : INFINITY;
  return {mean, error};
}

// Least-squares slope of v against t, with its standard error.
Estimate linearTrend(const std::vector<double>& t, const std::vector<double>& v) {
  const size_t n = t.size();
  double mt = 0, mv = 0;
  for (size_t k = 0; k < n; ++k) mt += t[k], mv += v[k];
  mt /= n, mv /= n;
  double stt = 0, stv = 0;
  for (size_t k = 0; k < n; ++k) stt += (t[k] - mt) * (t[k] - mt), stv += (t[k] - mt) * (v[k] - mv);
  const double slope = stv / stt;
  double rss = 0;
  for (size_t k = 0; k < n; ++k) {
    const double r = v[k] - mv - slope * (t[k] - mt);
    rss += r * r;
  }
  return {slope, std::sqrt(rss / (n - 2) / stt)};
}

size_t firstAtOrAfter(const std::vector<Sample>& s, double strain) {
  size_t k = 0;
  while (k < s.size() && s[k].strain < strain - 1e-12) ++k;
  return k;
}

}  // namespace

double detectTransientEnd(const std::vector<Sample>& s, double block) {
  if (s.empty()) return -1;
  std::vector<double> H, mu;
  for (const auto& x : s) H.push_back(x.H), mu.push_back(x.mu);
  // Samples close their interval at `strain`; the first interval starts at 0.
  const double total = s.back().strain;
  for (double t0 = 0; t0 + 2 * block <= total + 1e-9; t0 += 0.5 * block) {
    const size_t a = firstAtOrAfter(s, t0 + 1e-9), b = firstAtOrAfter(s, t0 + block + 1e-9),
                 c = firstAtOrAfter(s, t0 + 2 * block + 1e-9);
    const size_t cEnd = std::min(c + 1, s.size());
    if (b - a < 2 || cEnd - b < 2) continue;
    bool agree = true;
    for (const auto* q : {&H, &mu}) {
      const auto A = blockMean(*q, a, b, 4), B = blockMean(*q, b, cEnd, 4);
      if (std::abs(A.mean - B.mean) > 2 * std::hypot(A.error, B.error)) agree = false;
    }
    if (agree) return t0;
  }
  return -1;
}

SteadyState estimateWindow(const std::vector<Sample>& s, double fromStrain, double errorBlock) {
  SteadyState out;
  if (s.empty()) return out;
  const double total = s.back().strain;
  out.startStrain = fromStrain;
  out.endStrain = total;
  const size_t first = firstAtOrAfter(s, fromStrain + 1e-9);
  const size_t n = s.size() - first;
  out.samples = n;
  const double length = total - fromStrain;
  size_t blocks = static_cast<size_t>(std::floor(length / errorBlock + 1e-9));
  blocks = std::min(blocks, n);
  out.blocks = blocks;
  out.blockStrain = blocks ? length / blocks : 0;
  if (n == 0) return out;

  // One column per observable, one row per sample of the window.
  const auto names = s.front().fields();
  std::vector<std::vector<double>> columns(names.size());
  for (size_t k = first; k < s.size(); ++k) {
    const auto row = s[k].fields();
    for (size_t c = 0; c < row.size(); ++c) columns[c].push_back(row[c].second);
  }
  const size_t nb = std::max<size_t>(1, blocks);
  for (size_t c = 0; c < names.size(); ++c) {
    const bool rms = isRmsObservable(names[c].first);
    std::vector<double> blockValues;
    for (size_t q = 0; q < nb; ++q) {
      double sum = 0;
      size_t used = 0;
      for (size_t k = q * n / nb; k < (q + 1) * n / nb; ++k) {
        const double v = columns[c][k];
        if (std::isfinite(v)) sum += rms ? v * v : v, ++used;
      }
      if (used) blockValues.push_back(rms ? std::sqrt(sum / used) : sum / used);
    }
    Estimate e;
    e.mean = e.error = std::numeric_limits<double>::quiet_NaN();
    if (!blockValues.empty()) {
      double m = 0;
      for (double v : blockValues) m += v;
      m /= blockValues.size();
      double var = 0;
      for (double v : blockValues) var += (v - m) * (v - m);
      e.mean = m;
      if (blockValues.size() > 1)
        e.error = std::sqrt(var / (blockValues.size() - 1) / blockValues.size());
    }
    out.values[names[c].first] = e;
  }
  double P = 0, Dv = 0, Ds = 0, Dr = 0;
  for (size_t k = first; k < s.size(); ++k)
    P += s[k].P_ext, Dv += s[k].D_visc, Ds += s[k].D_slid, Dr += s[k].D_roll;
  out.energyResidual = std::abs(P - Dv - Ds - Dr) / P;
  if (nb >= 3) {
    for (size_t c = 0; c < names.size(); ++c) {
      const std::string name = names[c].first;
      if (name != "H" && name != "phi" && name != "mu") continue;
      std::vector<double> t, v;
      for (size_t q = 0; q < nb; ++q) {
        double sum = 0, strain = 0;
        size_t used = 0;
        for (size_t k = q * n / nb; k < (q + 1) * n / nb; ++k)
          if (std::isfinite(columns[c][k]))
            sum += columns[c][k], strain += s[first + k].strain, ++used;
        if (used) t.push_back(strain / used), v.push_back(sum / used);
      }
      if (t.size() < 3) continue;
      const Estimate slope = linearTrend(t, v);
      out.drift[name] = slope;
      const double change = slope.mean * length;
      if (std::abs(slope.mean) > 3 * slope.error) {
        std::ostringstream m;
        m.precision(3);
        m << name << " still drifts over the steady window: " << change << " over " << length
          << " strain (trend " << slope.mean << " +- " << slope.error
          << " per strain); run longer for steady values";
        out.driftWarnings.push_back(m.str());
      }
    }
  }
  return out;
}

SteadyState analyseSteadyState(const std::vector<Sample>& s, double transientBlock,
                               double errorBlock) {
  if (s.empty()) return SteadyState{};
  double start = detectTransientEnd(s, transientBlock);
  const bool reached = start >= 0;
  if (!reached) start = 0.5 * s.back().strain;
  SteadyState out = estimateWindow(s, start, errorBlock);
  out.reached = reached;
  return out;
}

}  // namespace shearlab
