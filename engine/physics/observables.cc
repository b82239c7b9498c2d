#include "engine/physics/observables.h"

#include "engine/physics/inertial_observables.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace shearlab {

void IntervalSums::add(const StepRecord& r, double stepDt) {
  ++steps;
  P_ext += r.P_ext;
  D_visc += r.D_visc;
  topX += r.walls.topX;
  topY += r.walls.topY;
  bottomX += r.walls.bottomX;
  bottomY += r.walls.bottomY;
  gap += r.gap;
  D_coll += r.D_coll;
  D_int += r.D_int;
  kineticRate += r.kineticChange / stepDt;
}

namespace {
struct SampleField {
  const char* name;
  double Sample::*member;
};
// Log order of the fields after "step".
constexpr SampleField kSampleFields[] = {
    {"time", &Sample::time},
    {"strain", &Sample::strain},
    {"H", &Sample::H},
    {"sigma", &Sample::sigma},
    {"sigma_bottom", &Sample::sigma_bottom},
    {"p", &Sample::p},
    {"p_bottom", &Sample::p_bottom},
    {"mu", &Sample::mu},
    {"J", &Sample::J},
    {"phi", &Sample::phi},
    {"L", &Sample::L},
    {"L_T", &Sample::L_T},
    {"L_R", &Sample::L_R},
    {"chi", &Sample::chi},
    {"z", &Sample::z},
    {"P_ext", &Sample::P_ext},
    {"D_visc", &Sample::D_visc},
    {"D_slid", &Sample::D_slid},
    {"D_roll", &Sample::D_roll},
    {"D_normal", &Sample::D_normal},
    {"energy_residual", &Sample::energy_residual},
    {"gamma_dot", &Sample::gamma_dot},
    {"Omega", &Sample::Omega},
    {"Dt_visc", &Sample::Dt_visc},
    {"Dt_slid", &Sample::Dt_slid},
    {"Dt_roll", &Sample::Dt_roll},
    {"Dt_cont", &Sample::Dt_cont},
    {"cont_visc_ratio", &Sample::cont_visc_ratio},
    {"preshear", &Sample::preshear},
    {"overlap_max", &Sample::overlap_max},
    {"overlap_mean", &Sample::overlap_mean},
    {"omega_mean", &Sample::omega_mean},
    {"contacts", &Sample::contacts},
    {"bulk_disks", &Sample::bulk_disks},
    {"bulk_contacts", &Sample::bulk_contacts},
    {"sliding_contacts", &Sample::sliding_contacts},
    {"rigid_clusters", &Sample::rigid_clusters},
    {"rigid_largest_share", &Sample::rigid_largest_share},
    {"rigid_spanning", &Sample::rigid_spanning},
    {"rigid_rotation", &Sample::rigid_rotation},
    {"I", &Sample::I},
    {"St", &Sample::St},
    {"E_kin", &Sample::E_kin},
    {"E_kin_na", &Sample::E_kin_na},
    {"dEkin_dt", &Sample::dEkin_dt},
    {"D_coll", &Sample::D_coll},
    {"D_int", &Sample::D_int},
    {"Dt_coll", &Sample::Dt_coll},
};
}  // namespace

std::vector<std::pair<const char*, double>> Sample::fields() const {
  std::vector<std::pair<const char*, double>> out;
  out.reserve(std::size(kSampleFields) + 1);
  out.emplace_back("step", static_cast<double>(step));
  for (const auto& f : kSampleFields) out.emplace_back(f.name, this->*f.member);
  return out;
}

void Sample::set(const std::string& name, double v) {
  if (name == "step") {
    step = static_cast<int64_t>(v);
    return;
  }
  for (const auto& f : kSampleFields)
    if (name == f.name) this->*f.member = v;
}

bool isRmsObservable(const std::string& name) {
  return name == "L" || name == "L_R";
}

double diskAreaInSlab(double yc, double r, double lo, double hi) {
  auto below = [&](double u) {  // area of the disk below height u
    const double s = std::clamp((u - yc) / r, -1.0, 1.0);
    return r * r * (0.5 * M_PI + s * std::sqrt(1 - s * s) + std::asin(s));
  };
  if (hi <= lo) return 0.0;
  return std::max(0.0, below(hi) - below(lo));
}

Sample measureSample(const SampleInputs& in, const IntervalSums& iv, const ContactPower& cp) {
  const State& s = *in.state;
  const Particles& p = s.p;
  const NeighborList& nl = *in.neighbors;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Sample out;
  out.step = s.step;
  out.time = s.time;
  out.strain = s.strain;

  const double steps = static_cast<double>(std::max<int64_t>(1, iv.steps));
  out.H = iv.gap / steps;
  out.sigma = -iv.topX / steps / s.Lx;
  out.sigma_bottom = iv.bottomX / steps / s.Lx;
  out.p = iv.topY / steps / s.Lx;
  out.p_bottom = -iv.bottomY / steps / s.Lx;
  out.mu = out.sigma / out.p;
  out.J = in.gammaDot / out.p;
  out.P_ext = iv.P_ext / steps;
  out.D_visc = iv.D_visc / steps;
  out.D_slid = cp.sliding / steps;
  out.D_roll = cp.rolling / steps;
  out.D_normal = cp.normal / steps;
  out.energy_residual = std::abs(out.P_ext - out.D_visc - out.D_slid - out.D_roll) / out.P_ext;
  out.gamma_dot = in.gammaDot;
  out.Omega = s.Lx * out.H;
  const double norm = out.Omega * out.p * in.gammaDot;
  out.Dt_visc = out.D_visc / norm;
  out.Dt_slid = out.D_slid / norm;
  out.Dt_roll = out.D_roll / norm;
  out.Dt_cont = (out.D_slid + out.D_roll) / norm;
  out.cont_visc_ratio = (out.D_slid + out.D_roll) / out.D_visc;
  out.preshear = in.preshear ? 1.0 : 0.0;

  // Bulk slab, a margin away from the wall surfaces. Positions are taken back to the step the
  // velocities and contact forces belong to (y_n = y - v_y dt).
  // Lees-Edwards: no walls, every disk is bulk and phi is that of the whole box.
  const double lo =
      in.periodicY ? -INFINITY : s.walls.yBottom + s.walls.surfaceBottom + in.bulkMargin;
  const double hi = in.periodicY ? INFINITY : s.walls.yTop + s.walls.surfaceTop - in.bulkMargin;
  auto yAtStep = [&](size_t i) { return p.y[i] - p.vy[i] * in.dt; };
  auto inBulk = [&](double y) { return y >= lo && y <= hi; };
  const double yOrigin = s.walls.yBottom;

  double area = 0, dv2 = 0, omega = 0;
  size_t bulk = 0;
  std::vector<uint8_t> isBulk(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    const double y = yAtStep(i);
    area += in.periodicY ? M_PI * p.R[i] * p.R[i] : diskAreaInSlab(y, p.R[i], lo, hi);
    if (!inBulk(y)) continue;
    isBulk[i] = 1;
    ++bulk;
    const double ux = p.vx[i] - in.gammaDot * (y - yOrigin);
    dv2 += ux * ux + p.vy[i] * p.vy[i];
    omega += p.w[i];
  }
  out.bulk_disks = static_cast<double>(bulk);
  const double slab = in.periodicY ? s.walls.gap() : hi - lo;
  out.phi = hi > lo ? area / (slab * s.Lx) : nan;
  const double rate = in.gammaDot;  // D = 1
  out.L = bulk ? std::sqrt(dv2 / bulk) / rate : nan;
  out.omega_mean = bulk ? omega / bulk : nan;

  double hSum = 0, hMax = 0, uTSum = 0, vr2Sum = 0;
  size_t contacts = 0, bulkContacts = 0, slidingBulk = 0, bulkDiskContacts = 0;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const double fn = nl.pairs[k].fn;
      if (fn <= 0) continue;
      const size_t j = static_cast<size_t>(nl.pairs[k].partner);
      const double h = fn / in.kn;
      ++contacts;
      hSum += h;
      hMax = std::max(hMax, h);
      bulkDiskContacts += isBulk[i] + isBulk[j];
      if (!p.isFree(i) || !p.isFree(j)) continue;
      const double yc = yAtStep(i) + (p.R[i] - 0.5 * h) * nl.pairs[k].ny;
      if (!inBulk(yc)) continue;
      ++bulkContacts;
      double dvx = p.vx[j] - p.vx[i], dvy = p.vy[j] - p.vy[i];
      if (nl.pairs[k].imageY)  // through the sheared image: its velocity (U, dH/dt) added
        dvx += nl.pairs[k].imageY * s.walls.topVx, dvy += nl.pairs[k].imageY * s.walls.topVy;
      vr2Sum += dvx * dvx + dvy * dvy;
      const bool sliding = in.friction ? nl.pairs[k].sliding != 0 : true;
      if (!sliding) continue;
      ++slidingBulk;
      const auto u = relativeVelocity(dvx, dvy, nl.pairs[k].nx, nl.pairs[k].ny,
                                      p.R[i] * p.w[i] + p.R[j] * p.w[j]);
      uTSum += std::abs(u.tangential);
    }
  out.contacts = static_cast<double>(contacts);
  out.bulk_contacts = static_cast<double>(bulkContacts);
  out.sliding_contacts = static_cast<double>(slidingBulk);
  out.overlap_max = hMax;
  out.overlap_mean = contacts ? hSum / contacts : 0.0;
  out.z = bulk ? static_cast<double>(bulkDiskContacts) / bulk : nan;
  out.chi = bulkContacts ? static_cast<double>(slidingBulk) / bulkContacts : nan;
  out.L_T = slidingBulk ? uTSum / slidingBulk / rate : nan;
  out.L_R = bulkContacts ? std::sqrt(vr2Sum / bulkContacts) / rate : nan;
  // The implicit step's term stays out of the residual, which so shows the scheme's own
  // dissipation (docs/physics.md "Implicit overdamped step").
  if (in.implicitStep) out.D_int = iv.D_int / steps;
  if (in.density > 0) measureInertial(in, iv, out);
  return out;
}

}  // namespace shearlab
