#include "gap_profiles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "engine/physics/drag.h"

namespace shearlab {
namespace {
constexpr uint32_t kSeriesFormat = 1;
constexpr double kStrainTolerance = 1e-9;  // as estimateWindow's window start
}  // namespace

GapProfile measureGapProfile(const SampleInputs& in, double kt) {
  const State& s = *in.state;
  const Particles& p = s.p;
  const NeighborList& nl = *in.neighbors;
  GapProfile out;
  out.samples = 1;

  // Positions, the top wall included, are one step ahead of the velocities and forces.
  auto yAtStep = [&](size_t i) { return p.y[i] - p.vy[i] * in.dt; };
  const double yb = s.walls.yBottom;  // the bottom wall is at rest
  const double H = s.walls.yTop - s.walls.topVy * in.dt - yb;
  if (!(H > 0) || !std::isfinite(H)) return out;  // no gap to bin (the guards stop such runs)
  const size_t n = std::max<size_t>(1, static_cast<size_t>(std::ceil(H)));
  out.bins.resize(n);
  const double Lx = s.Lx;
  auto binOf = [&](double y) { return static_cast<long>(std::floor(y - yb)); };
  const long last = static_cast<long>(n) - 1;

  // Planes below height y: k + 1/2 < y - y_b (a grain exactly on a plane counts as below it).
  auto planesBelow = [&](double y) {
    return std::clamp(static_cast<long>(std::ceil(y - yb - 0.5)), 0L, last + 1);
  };

  std::vector<double> vxSum(n, 0.0);
  const double cd = translationalDrag();
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    const double y = yAtStep(i), R = p.R[i];
    const long k = binOf(y);
    if (k >= 0 && k <= last) vxSum[k] += p.vx[i], out.bins[k].disks += 1;
    for (long b = std::max(0L, binOf(y - R)); b <= std::min(last, binOf(y + R)); ++b)
      out.bins[b].phi += diskAreaInSlab(y, R, yb + b, yb + b + 1);
    // Drag F^v = -c_d (V - V^a(y)) about the affine flow from y_b, as the integrator's. Booked
    // on the highest plane below the disk, then summed downwards, so that each plane holds the
    // drag of every free disk above it.
    const long m = planesBelow(y);
    if (m == 0) continue;
    out.bins[m - 1].dragXY += cd * (p.vx[i] - in.gammaDot * (y - yb));  // -F^v_x
    out.bins[m - 1].dragYY -= cd * p.vy[i];                             // +F^v_y
  }
  for (size_t k = n - 1; k-- > 0;) {
    out.bins[k].dragXY += out.bins[k + 1].dragXY;
    out.bins[k].dragYY += out.bins[k + 1].dragYY;
  }

  // Every contact whose branch segment crosses a plane y_b + k + 1/2 (lower end on or below
  // it, upper end above) adds the force on its upper grain from its lower one.
  const bool friction = in.friction && !nl.xi.empty();
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (pk.fn <= 0) continue;
      const size_t j = static_cast<size_t>(pk.partner);
      const double fT = friction ? -kt * nl.xi[k] : 0.0;
      double fx = pk.fn * pk.nx - fT * pk.ny;  // on j from i: f_N n + f_T t
      double fy = pk.fn * pk.ny + fT * pk.nx;
      double lo = yAtStep(i), hi = yAtStep(j);
      if (hi < lo) std::swap(lo, hi), fx = -fx, fy = -fy;  // i is the upper grain
      for (long b = planesBelow(lo), end = planesBelow(hi); b < end; ++b) {
        out.bins[b].sigmaXY -= fx;
        out.bins[b].sigmaYY += fy;
      }
    }

  for (size_t k = 0; k < n; ++k) {
    GapProfileBin& b = out.bins[k];
    b.y = static_cast<double>(k) + 0.5;
    b.vx = b.disks > 0 ? vxSum[k] / b.disks : std::numeric_limits<double>::quiet_NaN();
    b.vxAffine = in.gammaDot * b.y;
    b.phi /= Lx;  // bin area L_x * 1
    b.sigmaXY /= Lx;
    b.sigmaYY /= Lx;
    b.dragXY /= Lx;
    b.dragYY /= Lx;
  }
  return out;
}

void GapProfileSeries::append(double strain, GapProfile profile) {
  strains_.push_back(strain);
  profiles_.push_back(std::move(profile));
}

GapProfile GapProfileSeries::average(double fromStrain, double toStrain) const {
  GapProfile out;
  std::vector<double> vxSum;
  for (size_t q = 0; q < profiles_.size(); ++q) {
    if (strains_[q] < fromStrain + kStrainTolerance || strains_[q] > toStrain + kStrainTolerance)
      continue;
    const auto& bins = profiles_[q].bins;
    ++out.samples;
    if (bins.size() > out.bins.size()) {
      const size_t old = out.bins.size();
      out.bins.resize(bins.size());
      vxSum.resize(bins.size(), 0.0);
      for (size_t k = old; k < bins.size(); ++k) out.bins[k].samples = 0;
    }
    for (size_t k = 0; k < bins.size(); ++k) {
      GapProfileBin& a = out.bins[k];
      const GapProfileBin& b = bins[k];
      if (b.disks > 0) vxSum[k] += b.vx * b.disks;  // an empty bin's vx is NaN
      a.vxAffine += b.vxAffine;
      a.phi += b.phi;
      a.sigmaXY += b.sigmaXY;
      a.sigmaYY += b.sigmaYY;
      a.dragXY += b.dragXY;
      a.dragYY += b.dragYY;
      a.disks += b.disks;
      a.samples += 1;
    }
  }
  for (size_t k = 0; k < out.bins.size(); ++k) {
    GapProfileBin& a = out.bins[k];
    a.y = static_cast<double>(k) + 0.5;
    a.vx = a.disks > 0 ? vxSum[k] / a.disks : std::numeric_limits<double>::quiet_NaN();
    const double m = a.samples;  // >= 1: a bin exists only if some sample had it
    a.vxAffine /= m;
    a.phi /= m;
    a.sigmaXY /= m;
    a.sigmaYY /= m;
    a.dragXY /= m;
    a.dragYY /= m;
    a.disks /= m;
  }
  return out;
}

void GapProfileSeries::save(BinaryWriter& o) const {
  o.put(kSeriesFormat);
  o.put(strains_);
  for (const GapProfile& g : profiles_) {
    o.put(g.bins);
    o.put<uint64_t>(g.samples);
  }
}

void GapProfileSeries::load(BinaryReader& in) {
  if (in.read<uint32_t>() != kSeriesFormat) throw CheckpointError("unknown gap profile format");
  std::vector<double> strains;
  in.get(strains);
  std::vector<GapProfile> profiles(strains.size());  // bounded: strains were read from the data
  for (GapProfile& g : profiles) {
    in.get(g.bins);
    g.samples = static_cast<size_t>(in.read<uint64_t>());
  }
  strains_ = std::move(strains);
  profiles_ = std::move(profiles);
}

}  // namespace shearlab
