#include "steady_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace shearlab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = 1e-9;  // strain tolerance of window edges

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

// Mean of the finite values and the standard error of that mean, treating them as independent
// (they are block values).
Estimate meanAndError(const std::vector<double>& v) {
  double m = 0;
  size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) m += x, ++n;
  if (n == 0) return {kNaN, kNaN};
  m /= static_cast<double>(n);
  double var = 0;
  for (double x : v)
    if (std::isfinite(x)) var += (x - m) * (x - m);
  return {m, n > 1 ? std::sqrt(var / static_cast<double>((n - 1) * n)) : kNaN};
}

// Least-squares slope of v against t over the finite points, with its standard error.
Estimate linearTrend(const std::vector<double>& t, const std::vector<double>& v) {
  std::vector<double> tt, vv;
  for (size_t k = 0; k < t.size(); ++k)
    if (std::isfinite(v[k])) tt.push_back(t[k]), vv.push_back(v[k]);
  const size_t n = tt.size();
  if (n < 3) return {kNaN, kNaN};
  double mt = 0, mv = 0;
  for (size_t k = 0; k < n; ++k) mt += tt[k], mv += vv[k];
  mt /= n, mv /= n;
  double stt = 0, stv = 0;
  for (size_t k = 0; k < n; ++k)
    stt += (tt[k] - mt) * (tt[k] - mt), stv += (tt[k] - mt) * (vv[k] - mv);
  if (!(stt > 0)) return {kNaN, kNaN};
  const double slope = stv / stt;
  double rss = 0;
  for (size_t k = 0; k < n; ++k) {
    const double r = vv[k] - mv - slope * (tt[k] - mt);
    rss += r * r;
  }
  return {slope, std::sqrt(rss / (n - 2) / stt)};
}

// Samples close their interval at `strain`, so a window starting at t0 takes the samples with
// strain > t0. Strain never decreases along the log.
size_t firstAfter(const std::vector<Sample>& s, double strain) {
  return static_cast<size_t>(
      std::upper_bound(s.begin(), s.end(), strain + kEps,
                       [](double x, const Sample& a) { return x < a.strain; }) -
      s.begin());
}

std::string num(double v) {
  std::ostringstream m;
  m.precision(3);
  m << v;
  return m.str();
}

// The quantities the criteria need, as prefix sums so that any window's block means cost O(1)
// per block: the search over candidate starts stays cheap on long runs.
class Prefix {
 public:
  enum Column { kStrain, kH, kPhi, kSigma, kP, kPBottom, kSigmaBottom, kDp, kDs, kColumns };

  explicit Prefix(const std::vector<Sample>& s) {
    const size_t n = s.size();
    for (int c = 0; c < kColumns; ++c) {
      sum_[c].assign(n + 1, 0.0);
      count_[c].assign(n + 1, 0);
      offset_[c] = kNaN;
    }
    for (size_t k = 0; k < n; ++k) {
      const Sample& x = s[k];
      const double row[kColumns] = {x.strain,
                                    x.H,
                                    x.phi,
                                    x.sigma,
                                    x.p,
                                    x.p_bottom,
                                    x.sigma_bottom,
                                    x.p_bottom - x.p,
                                    x.sigma_bottom - x.sigma};
      for (int c = 0; c < kColumns; ++c) {
        const bool ok = std::isfinite(row[c]);
        // Sums relative to the first value: a constant column then sums to exact zeros and
        // differences of prefix sums add no roundoff drift.
        if (ok && std::isnan(offset_[c])) offset_[c] = row[c];
        sum_[c][k + 1] = sum_[c][k] + (ok ? row[c] - offset_[c] : 0.0);
        count_[c][k + 1] = count_[c][k] + (ok ? 1 : 0);
      }
    }
  }
  // Mean of the finite values of column c over samples [lo, hi); NaN if there are none.
  double mean(int c, size_t lo, size_t hi) const {
    const size_t used = count_[c][hi] - count_[c][lo];
    if (used == 0) return kNaN;
    return offset_[c] + (sum_[c][hi] - sum_[c][lo]) / static_cast<double>(used);
  }

 private:
  std::vector<double> sum_[kColumns];
  std::vector<size_t> count_[kColumns];
  double offset_[kColumns];
};

// Blocks of a window of samples [first, n): block q holds [first + q m / nb, first + (q+1) m / nb)
// with m = n - first.
struct Blocks {
  size_t first = 0, n = 0, count = 0;
  size_t lo(size_t q) const { return first + q * (n - first) / count; }
  size_t hi(size_t q) const { return first + (q + 1) * (n - first) / count; }
};

Blocks blocksOf(const std::vector<Sample>& s, size_t first, double length, double errorBlock) {
  Blocks b;
  b.first = first, b.n = s.size();
  const size_t blocks = static_cast<size_t>(std::floor(length / errorBlock + kEps));
  b.count = std::min(blocks, b.n - first);
  return b;
}

const char* const kDriftNames[] = {"H", "phi", "mu", "p_bottom"};

// Criteria (b)-(d) on the window [first, n) of length `length`: drifts, force balance, block
// count, and the reasons for every failure. Without `explain` it stops at the first failure and
// composes no words (the candidate search only needs pass or fail).
struct Verdict {
  std::map<std::string, Drift> drift;
  WallBalance pressure, shear;
  std::vector<std::string> reasons;
  bool pass = true;
};

Verdict judge(const Prefix& pre, const Blocks& b, double length, const SteadyCriteria& c,
              bool explain) {
  Verdict v;
  auto fail = [&](auto&& words) {
    v.pass = false;
    if (explain) v.reasons.push_back(words());
  };
  const size_t nb = b.count;
  if (nb < static_cast<size_t>(std::max(1, c.minBlocks))) {
    fail([&] {
      std::ostringstream m;
      m << "only " << nb << (nb == 1 ? " block" : " blocks") << " of " << num(c.errorBlock)
        << " strain (need " << c.minBlocks << ")";
      return m.str();
    });
    if (!explain) return v;
  }
  if (nb == 0) return v;
  auto column = [&](int col) {
    std::vector<double> out(nb);
    for (size_t q = 0; q < nb; ++q) out[q] = pre.mean(col, b.lo(q), b.hi(q));
    return out;
  };
  const std::vector<double> p = column(Prefix::kP);

  // (c) Both walls carry the same load in a steady state; during dilation the drag on the grains
  // makes them differ.
  const double floor = c.balanceFloor * std::abs(meanAndError(p).mean);
  auto balance = [&](int top, int bottom, int diff, const char* what, WallBalance& w) {
    w.top = meanAndError(top == Prefix::kP ? p : column(top));
    w.bottom = meanAndError(column(bottom));
    w.difference = meanAndError(column(diff));
    if (nb < 2 || !std::isfinite(w.difference.mean)) return;
    w.evaluated = true;
    const double sigmaTol = c.sigmas * w.difference.error;
    w.tolerance = std::isfinite(floor) ? std::max(sigmaTol, floor) : sigmaTol;
    w.balanced = !(std::abs(w.difference.mean) > w.tolerance);
    if (w.balanced) return;
    fail([&] {
      std::ostringstream m;
      m << "bottom wall " << what << " " << num(w.bottom.mean) << " vs top " << num(w.top.mean)
        << " (difference " << num(w.difference.mean) << " +- " << num(w.difference.error)
        << "): not in force balance";
      return m.str();
    });
  };
  balance(Prefix::kP, Prefix::kPBottom, Prefix::kDp, "pressure", v.pressure);
  if (!v.pass && !explain) return v;
  balance(Prefix::kSigma, Prefix::kSigmaBottom, Prefix::kDs, "shear stress", v.shear);
  if (!v.pass && !explain) return v;

  // (b) A drift must be statistically real (|slope| > 2 sigma_slope) and matter against the
  // window's own error bar (|change| > 2 x error of the mean); a relative change below 1e-9 is
  // roundoff.
  if (nb < 3) return v;
  const std::vector<double> t = column(Prefix::kStrain);
  for (const char* name : kDriftNames) {
    const std::string q = name;
    std::vector<double> x;
    if (q == "mu") {
      x = column(Prefix::kSigma);
      for (size_t k = 0; k < nb; ++k) x[k] /= p[k];
    } else {
      x = column(q == "H" ? Prefix::kH : q == "phi" ? Prefix::kPhi : Prefix::kPBottom);
    }
    const Estimate slope = linearTrend(t, x);
    if (!std::isfinite(slope.mean)) continue;
    const Estimate mean = meanAndError(x);
    Drift d;
    d.perStrain = slope.mean, d.error = slope.error;
    d.change = slope.mean * length;
    d.meanError = mean.error;
    d.significant = std::abs(slope.mean) > c.sigmas * slope.error &&
                    std::abs(d.change) > c.sigmas * mean.error &&
                    std::abs(d.change) > 1e-9 * std::abs(mean.mean);
    if (d.significant) {
      fail([&] {
        std::ostringstream m;
        m << name << " drifts by " << num(d.change) << " over the " << num(length)
          << "-strain window (error " << num(d.meanError) << ")";
        return m.str();
      });
      if (!explain) return v;
    }
    v.drift[name] = d;
  }
  return v;
}

// An observable reported as a ratio of block means: per-sample numerator and denominator.
struct Ratio {
  const char* name;
  double (*numerator)(const Sample&);
  double (*denominator)(const Sample&);
};
const Ratio kRatios[] = {
    {"mu", [](const Sample& s) { return s.sigma; }, [](const Sample& s) { return s.p; }},
    {"mu_bottom", [](const Sample& s) { return s.sigma_bottom; },
     [](const Sample& s) { return s.p_bottom; }},
    {"J", [](const Sample& s) { return s.gamma_dot; }, [](const Sample& s) { return s.p; }},
    {"cont_visc_ratio", [](const Sample& s) { return s.D_slid + s.D_roll; },
     [](const Sample& s) { return s.D_visc; }},
};
// Dt_X = <D_X> / (<Omega> <p> <gamma_dot>): the denominator is a product of block means.
const Ratio kDissipations[] = {
    // denominators: see fillValues
    {"Dt_visc", [](const Sample& s) { return s.D_visc; }, nullptr},
    {"Dt_slid", [](const Sample& s) { return s.D_slid; }, nullptr},
    {"Dt_roll", [](const Sample& s) { return s.D_roll; }, nullptr},
    {"Dt_cont", [](const Sample& s) { return s.D_slid + s.D_roll; }, nullptr},
    {"Dt_coll", [](const Sample& s) { return s.D_coll; }, nullptr},  // inertial only
};

// Means and errors of every observable over the window's blocks.
void fillValues(const std::vector<Sample>& s, const Blocks& b, SteadyState& out) {
  const size_t nb = std::max<size_t>(1, b.count);
  const Blocks bb{b.first, b.n, nb};
  const auto names = s.front().fields();
  // One column per observable, one row per sample of the window.
  std::vector<std::vector<double>> columns(names.size());
  for (auto& c : columns) c.reserve(b.n - b.first);
  for (size_t k = b.first; k < b.n; ++k) {
    const auto row = s[k].fields();
    for (size_t c = 0; c < row.size(); ++c) columns[c].push_back(row[c].second);
  }
  for (size_t c = 0; c < names.size(); ++c) {
    const bool rms = isRmsObservable(names[c].first);
    std::vector<double> blockValues;
    for (size_t q = 0; q < nb; ++q) {
      double sum = 0;
      size_t used = 0;
      for (size_t k = bb.lo(q); k < bb.hi(q); ++k) {
        const double v = columns[c][k - b.first];
        if (std::isfinite(v)) sum += rms ? v * v : v, ++used;
      }
      if (used) blockValues.push_back(rms ? std::sqrt(sum / used) : sum / used);
    }
    Estimate e = meanAndError(blockValues);
    out.values[names[c].first] = e;
  }
  // Ratios: the mean is the ratio of the block-averaged numerator and denominator, the error
  // the standard error of the per-block ratios.
  auto blockMeanOf = [&](double (*f)(const Sample&), size_t q) {
    double sum = 0;
    size_t used = 0;
    for (size_t k = bb.lo(q); k < bb.hi(q); ++k) {
      const double v = f(s[k]);
      if (std::isfinite(v)) sum += v, ++used;
    }
    return used ? sum / used : kNaN;
  };
  auto store = [&](const char* name, const std::vector<double>& num,
                   const std::vector<double>& den) {
    std::vector<double> ratios(nb);
    for (size_t q = 0; q < nb; ++q) ratios[q] = num[q] / den[q];
    Estimate e;
    e.mean = meanAndError(num).mean / meanAndError(den).mean;
    e.error = meanAndError(ratios).error;
    out.values[name] = e;
  };
  for (const Ratio& r : kRatios) {
    std::vector<double> num(nb), den(nb);
    for (size_t q = 0; q < nb; ++q)
      num[q] = blockMeanOf(r.numerator, q), den[q] = blockMeanOf(r.denominator, q);
    store(r.name, num, den);
  }
  std::vector<double> omega(nb), p(nb), rate(nb);
  for (size_t q = 0; q < nb; ++q) {
    omega[q] = blockMeanOf([](const Sample& x) { return x.Omega; }, q);
    p[q] = blockMeanOf([](const Sample& x) { return x.p; }, q);
    rate[q] = blockMeanOf([](const Sample& x) { return x.gamma_dot; }, q);
  }
  // Products of block means for the denominator; the overall one uses the window means.
  for (const Ratio& r : kDissipations) {
    std::vector<double> num(nb), ratios(nb);
    for (size_t q = 0; q < nb; ++q) {
      num[q] = blockMeanOf(r.numerator, q);
      ratios[q] = num[q] / (omega[q] * p[q] * rate[q]);
    }
    Estimate e;
    e.mean = meanAndError(num).mean /
             (meanAndError(omega).mean * meanAndError(p).mean * meanAndError(rate).mean);
    e.error = meanAndError(ratios).error;
    out.values[r.name] = e;
  }
  double P = 0, Dv = 0, Ds = 0, Dr = 0, inertial = 0;
  for (size_t k = b.first; k < b.n; ++k) {
    P += s[k].P_ext, Dv += s[k].D_visc, Ds += s[k].D_slid, Dr += s[k].D_roll;
    // Inertial runs: collisions and the kinetic energy's change (null, skipped, otherwise).
    if (std::isfinite(s[k].D_coll)) inertial += s[k].D_coll + s[k].dEkin_dt;
  }
  out.energyResidual = std::abs(P - Dv - Ds - Dr - inertial) / P;
}

SteadyState judgeWindow(const std::vector<Sample>& s, const Prefix& pre, double fromStrain,
                        const SteadyCriteria& c) {
  SteadyState out;
  out.criteria = c;
  out.preshearEnd = preshearEnd(s);
  out.startStrain = fromStrain;
  out.endStrain = s.back().strain;
  const size_t first = firstAfter(s, fromStrain);
  out.samples = s.size() - first;
  const double length = out.endStrain - fromStrain;
  const Blocks b = blocksOf(s, first, length, c.errorBlock);
  out.blocks = b.count;
  out.blockStrain = b.count ? length / b.count : 0;
  if (out.samples == 0) {
    out.reasons.push_back("no samples after strain " + num(fromStrain));
    return out;
  }
  Verdict v = judge(pre, b, length, c, true);
  out.drift = std::move(v.drift);
  out.pressure = v.pressure, out.shear = v.shear;
  out.reasons = std::move(v.reasons);
  fillValues(s, b, out);
  return out;
}

// How much further a relaxing quantity must run. Fits x(t) = x_inf + A exp(-t/tau) to block
// means (t, v). tau: for an exponential the least-squares slopes m1, m2 over two equally long
// halves have the exact ratio exp(-(c2 - c1)/tau), c the halves' centres, whatever the noise
// level. Given tau the model is linear in x_inf and A, fitted over all blocks; its residuals
// give the block scatter without the drift. The quantity is settled once |A| exp(-t/tau) is
// below the error bar of a minimal window (scatter / sqrt(minBlocks)); the run then needs one
// such window more. Returns NaN when there is no fit (too few blocks, no clear trend, or a
// drift that does not decay), with the reason in `method`.
double relaxationNeeds(const std::vector<double>& t, const std::vector<double>& v, double end,
                       const SteadyCriteria& c, std::string& method) {
  std::vector<double> tt, vv;  // finite blocks only
  for (size_t k = 0; k < t.size(); ++k)
    if (std::isfinite(v[k])) tt.push_back(t[k]), vv.push_back(v[k]);
  const size_t n = tt.size(), h = n / 2;
  if (h < 3) {
    method = "too few blocks to fit a relaxation";
    return kNaN;
  }
  const std::vector<double> t1(tt.begin(), tt.begin() + h), v1(vv.begin(), vv.begin() + h);
  const std::vector<double> t2(tt.end() - h, tt.end()), v2(vv.end() - h, vv.end());
  const Estimate m1 = linearTrend(t1, v1), m2 = linearTrend(t2, v2);
  if (!std::isfinite(m1.mean) || !std::isfinite(m2.mean) ||
      !(std::abs(m1.mean) > c.sigmas * m1.error)) {
    method = "no clear trend to fit";
    return kNaN;
  }
  if (m1.mean * m2.mean <= 0 || std::abs(m2.mean) >= std::abs(m1.mean)) {
    method = "the drift does not decay";
    return kNaN;
  }
  const double c1 = meanAndError(t1).mean, c2 = meanAndError(t2).mean;
  const double tau = (c2 - c1) / std::log(m1.mean / m2.mean);
  // x = x_inf + A e, e = exp(-(t - end)/tau): A is the deviation left at the end of the run.
  std::vector<double> e(n);
  for (size_t k = 0; k < n; ++k) e[k] = std::exp(-(tt[k] - end) / tau);
  const double me = meanAndError(e).mean, mv = meanAndError(vv).mean;
  double see = 0, sev = 0;
  for (size_t k = 0; k < n; ++k)
    see += (e[k] - me) * (e[k] - me), sev += (e[k] - me) * (vv[k] - mv);
  const double A = sev / see;
  double rss = 0;
  for (size_t k = 0; k < n; ++k) {
    const double r = vv[k] - mv - A * (e[k] - me);
    rss += r * r;
  }
  const double scatter = std::sqrt(rss / static_cast<double>(n - 3));  // x_inf, A and tau
  const double error = scatter / std::sqrt(static_cast<double>(std::max(1, c.minBlocks)));
  const double settled = std::abs(A) > error ? end + tau * std::log(std::abs(A) / error) : end;
  std::ostringstream m;
  m << "exponential approach, tau " << num(tau) << " strain, " << num(A) << " still to go";
  method = m.str();
  return settled + c.minBlocks * c.errorBlock - end;
}

// Further strain a run that is not steady needs, the largest over the reasons it failed.
void estimateMoreStrain(const std::vector<Sample>& s, const SteadyCriteria& c, SteadyState& out) {
  const double pre = out.preshearEnd, end = out.endStrain;
  const double window = c.minBlocks * c.errorBlock;
  const double doubled = std::max(end - pre, window);  // as long again as the run after pre-shear
  double best = -1;
  auto consider = [&](double more, const std::string& quantity, const std::string& method) {
    if (more > best) best = more, out.moreStrainQuantity = quantity, out.moreStrainMethod = method;
  };
  // Block means of every post-pre-shear block for the relaxation fits.
  const size_t first = firstAfter(s, pre);
  const Blocks b = blocksOf(s, first, end - pre, c.errorBlock);
  std::vector<double> t(b.count);
  for (size_t q = 0; q < b.count; ++q) {
    double sum = 0;
    for (size_t k = b.lo(q); k < b.hi(q); ++k) sum += s[k].strain;
    t[q] = sum / (b.hi(q) - b.lo(q));
  }
  auto blockSeries = [&](auto value) {
    std::vector<double> v(b.count);
    for (size_t q = 0; q < b.count; ++q) {
      double num = 0, den = 0;
      size_t used = 0;
      for (size_t k = b.lo(q); k < b.hi(q); ++k) {
        const auto nd = value(s[k]);
        if (std::isfinite(nd.first) && std::isfinite(nd.second))
          num += nd.first, den += nd.second, ++used;
      }
      v[q] = used ? num / den : kNaN;
    }
    return v;
  };
  auto fit = [&](const std::string& quantity, const std::vector<double>& v) {
    std::string method;
    const double needs = relaxationNeeds(t, v, end, c, method);
    if (std::isnan(needs))
      consider(doubled, quantity, method + ": run as long again");
    else
      consider(std::max(needs, window), quantity, method);
  };
  using Pair = std::pair<double, double>;
  for (const auto& [name, d] : out.drift) {
    if (!d.significant) continue;
    if (name == "H") fit(name, blockSeries([](const Sample& x) { return Pair{x.H, 1.0}; }));
    if (name == "phi") fit(name, blockSeries([](const Sample& x) { return Pair{x.phi, 1.0}; }));
    if (name == "mu") fit(name, blockSeries([](const Sample& x) { return Pair{x.sigma, x.p}; }));
    if (name == "p_bottom")
      fit(name, blockSeries([](const Sample& x) { return Pair{x.p_bottom, 1.0}; }));
  }
  if (out.pressure.evaluated && !out.pressure.balanced)
    fit("p_bottom - p", blockSeries([](const Sample& x) { return Pair{x.p_bottom - x.p, 1.0}; }));
  if (out.shear.evaluated && !out.shear.balanced)
    fit("sigma_bottom - sigma", blockSeries([](const Sample& x) {
          return Pair{x.sigma_bottom - x.sigma, 1.0};
        }));
  if (out.transientEnd < 0)
    consider(doubled, "H and mu", "the block test never passed: run as long again");
  // The longest window the search could use starts where the block test passed.
  const double start = std::max(pre, out.transientEnd);
  if (out.transientEnd >= 0 && end - start < window - kEps)
    consider(window - (end - start), "blocks",
             "a window of " + std::to_string(c.minBlocks) + " blocks after the start-up transient");
  if (best < 0) consider(doubled, "", "no specific cause: run as long again");
  out.moreStrain = best;
}

}  // namespace

double preshearEnd(const std::vector<Sample>& s) {
  for (size_t k = s.size(); k-- > 0;)
    if (s[k].preshear != 0) return s[k].strain;
  return 0;
}

double detectTransientEnd(const std::vector<Sample>& s, double block, double fromStrain) {
  if (s.empty()) return -1;
  std::vector<double> H, mu;
  H.reserve(s.size()), mu.reserve(s.size());
  for (const auto& x : s) H.push_back(x.H), mu.push_back(x.mu);
  const double total = s.back().strain;
  for (double t0 = fromStrain; t0 + 2 * block <= total + kEps; t0 += 0.5 * block) {
    const size_t a = firstAfter(s, t0), b = firstAfter(s, t0 + block),
                 c = firstAfter(s, t0 + 2 * block);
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

SteadyState estimateWindow(const std::vector<Sample>& s, double fromStrain,
                           const SteadyCriteria& c) {
  if (s.empty()) return SteadyState{};
  return judgeWindow(s, Prefix(s), fromStrain, c);
}

SteadyState estimateWindow(const std::vector<Sample>& s, double fromStrain, double errorBlock) {
  SteadyCriteria c;
  c.errorBlock = errorBlock;
  return estimateWindow(s, fromStrain, c);
}

SteadyState analyseSteadyState(const std::vector<Sample>& s, const SteadyCriteria& c) {
  if (s.empty()) {
    SteadyState out;
    out.criteria = c;
    out.reasons.push_back("no samples");
    return out;
  }
  const Prefix pre(s);
  // Where the series starts: after the pre-shear, or where its first sample's interval began
  // (a run's samples since its last edit start late).
  const double interval = s.size() > 1 ? s[1].strain - s[0].strain : s[0].strain;
  const double preEnd = std::max(preshearEnd(s), s.front().strain - interval),
               end = s.back().strain;
  const double transient = detectTransientEnd(s, c.transientBlock, preEnd);
  const double window = c.minBlocks * c.errorBlock;
  // Candidates on the block test's own grid, so the first one is where (a) first passed; the
  // criteria (b)-(d) use only prefix sums, so each costs O(blocks).
  if (transient >= 0) {
    const double step = 0.5 * c.transientBlock;
    for (int k = 0;; ++k) {
      const double t0 = preEnd + k * step;
      if (t0 + window > end + kEps) break;
      if (t0 < transient - kEps) continue;
      const size_t first = firstAfter(s, t0);
      const Blocks b = blocksOf(s, first, end - t0, c.errorBlock);
      if (!judge(pre, b, end - t0, c, false).pass) continue;
      SteadyState out = judgeWindow(s, pre, t0, c);
      out.reached = true;
      out.transientEnd = transient;
      return out;
    }
  }
  SteadyState out = judgeWindow(s, pre, preEnd + 0.5 * (end - preEnd), c);
  out.transientEnd = transient;
  if (transient < 0) {
    out.reasons.insert(out.reasons.begin(),
                       "H and mu never settle: no two successive " + num(c.transientBlock) +
                           "-strain blocks after the pre-shear agree within 2 sigma");
  } else if (transient > out.startStrain + kEps) {
    out.reasons.insert(out.reasons.begin(),
                       "H and mu still relax at the window start " + num(out.startStrain) +
                           ": successive " + num(c.transientBlock) +
                           "-strain blocks first agree from strain " + num(transient));
  }
  // The second half can pass every test although no grid start did; it is then a state point.
  out.reached = out.reasons.empty();
  if (!out.reached) estimateMoreStrain(s, c, out);
  return out;
}

SteadyState analyseSteadyState(const std::vector<Sample>& s, double transientBlock,
                               double errorBlock) {
  SteadyCriteria c;
  c.transientBlock = transientBlock;
  c.errorBlock = errorBlock;
  return analyseSteadyState(s, c);
}

double strainWhenFirstSteady(const std::vector<Sample>& samples, const SteadyCriteria& c) {
  std::vector<Sample> head;
  double cut = c.errorBlock;
  for (const Sample& s : samples) {
    head.push_back(s);
    if (s.strain + 1e-9 < cut) continue;
    cut += c.errorBlock;
    if (analyseSteadyState(head, c).reached) return s.strain;
  }
  return INFINITY;
}

}  // namespace shearlab
