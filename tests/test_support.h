// Small builders shared by the tests: hand-placed disks and quick sheared scenes.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/physics/contacts.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/simulation.h"
#include "engine/physics/state.h"
#include "engine/scene/scene.h"

namespace shearlab::testing {

struct Disk {
  double x, y, R;
  Kind kind = Kind::Free;
};

// Disks in a wide x-periodic box (ids in the given order).
inline State placeDisks(const std::vector<Disk>& disks, double Lx = 50.0) {
  State s;
  s.Lx = Lx;
  s.p.resize(disks.size());
  for (size_t i = 0; i < disks.size(); ++i) {
    s.p.x[i] = disks[i].x;
    s.p.y[i] = disks[i].y;
    s.p.R[i] = disks[i].R;
    s.p.kind[i] = static_cast<uint8_t>(disks[i].kind);
    s.p.id[i] = static_cast<int32_t>(i);
  }
  return s;
}

inline size_t indexOf(const State& s, int32_t id) {
  for (size_t i = 0; i < s.p.size(); ++i)
    if (s.p.id[i] == id) return i;
  return s.p.size();
}

// Largest distance between the same free disk in two simulations.
inline double largestSeparation(const Simulation& a, const Simulation& b) {
  const Particles &p = a.state().p, &q = b.state().p;
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.isFree(i)) continue;
    const size_t j = indexOf(b.state(), p.id[i]);
    worst = std::max(worst, std::hypot(p.x[i] - q.x[j], p.y[i] - q.y[j]));
  }
  return worst;
}

// One force pass; returns the lagged contact power it computed.
inline ContactPower forcePass(State& s, NeighborList& nl, const ContactLaw& law, double dt,
                              bool previousValid = true) {
  ContactPower p;
  computeContactForces(s, nl, law, dt, previousValid, p, 1);
  return p;
}

// A small sheared scene that prepares quickly (direct placement, relaxed overlaps).
inline Scene quickScene(int64_t N = 150, double mu = 0.5, double J = 0.05, double strain = 2.0) {
  Scene s;
  s.name = "test";
  s.N = N;
  s.mu_p = mu;
  s.J = J;
  s.strain = strain;
  s.seed = 3;
  s.preparation = Preparation::Direct;  // the default start: the estimated flow phi
  s.sample_every = 0.05;
  s.transient_block = 0.5;
  s.error_block = 0.25;
  s.bulk_margin = 1.5;
  return s;
}

// Sum over all grains of V . F + omega tau (walls with their imposed velocities).
inline double bodyPower(const State& s) {
  double sum = 0;
  for (size_t i = 0; i < s.p.size(); ++i)
    sum += s.p.vx[i] * s.p.fx[i] + s.p.vy[i] * s.p.fy[i] + s.p.w[i] * s.p.tq[i];
  return sum;
}

// Sum of the magnitudes of the terms of bodyPower: the scale of its rounding error (terms
// cancel, e.g. while the pre-shear moves every grain with the dilating wall).
inline double bodyPowerMagnitude(const State& s) {
  double sum = 0;
  for (size_t i = 0; i < s.p.size(); ++i)
    sum += std::abs(s.p.vx[i] * s.p.fx[i]) + std::abs(s.p.vy[i] * s.p.fy[i]) +
           std::abs(s.p.w[i] * s.p.tq[i]);
  return sum;
}

// An inertial sample's balance terms: the sum of their magnitudes, and the whole balance
// P_ext - D_visc - D_cont - D_coll - dE_kin/dt - D_int over it (zero to rounding in every
// sample).
inline double inertialSampleScale(const Sample& s) {
  return std::abs(s.P_ext) + std::abs(s.D_visc) + std::abs(s.D_normal) + std::abs(s.D_slid) +
         std::abs(s.D_roll) + std::abs(s.D_coll) + std::abs(s.dEkin_dt) + std::abs(s.D_int);
}
inline double inertialSampleImbalance(const Sample& s) {
  return (s.P_ext - s.D_visc - s.D_normal - s.D_slid - s.D_roll - s.D_coll - s.dEkin_dt - s.D_int) /
         inertialSampleScale(s);
}

// Elastic energy of the normal springs of the stored contacts.
inline double normalElasticEnergy(const NeighborList& nl, double kn) {
  double e = 0;
  for (const PairState& pk : nl.pairs) e += 0.5 * pk.fn * pk.fn / kn;
  return e;
}

}  // namespace shearlab::testing
