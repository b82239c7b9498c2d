// Contact forces: harmonic normal spring, tangential spring k_t with a Coulomb cap (sliding vs
// rolling), torques. One pass over the neighbour list per step does, for each pair and in the
// order of docs/physics.md: the power u . f of the previous step's contact (with the velocities
// of that step, still stored), xi += u_T dt, then the new overlap, cap and forces.
#pragma once
#include <functional>

#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"
#include "engine/physics/thread_team.h"

namespace shearlab {

struct ContactLaw {
  double kn = 1000;
  double kt = 500;
  double mu = 0;  // 0: frictionless, no tangential state or torques at all
  bool friction() const { return mu > 0; }
};

// Powers dissipated by contacts (>= 0 when dissipating): -sum u_N f_N (normal, the rate of
// elastic energy change), and -sum u_T f_T over sliding and over rolling contacts.
struct ContactPower {
  double normal = 0, sliding = 0, rolling = 0;
  double total() const { return normal + sliding + rolling; }
  ContactPower& operator+=(const ContactPower& o) {
    normal += o.normal, sliding += o.sliding, rolling += o.rolling;
    return *this;
  }
  ContactPower& operator-=(const ContactPower& o) {
    normal -= o.normal, sliding -= o.sliding, rolling -= o.rolling;
    return *this;
  }
  ContactPower& operator*=(double factor) {
    normal *= factor, sliding *= factor, rolling *= factor;
    return *this;
  }
};
inline ContactPower operator-(ContactPower a, const ContactPower& b) {
  return a -= b;
}
inline ContactPower operator*(ContactPower a, double factor) {
  return a *= factor;
}

// Relative velocity of j's contact point with respect to i's, along n and t = (-n_y, n_x).
struct RelativeVelocity {
  double normal, tangential;
};
inline RelativeVelocity relativeVelocity(double dvx, double dvy, double nx, double ny,
                                         double spinSum /* R_i w_i + R_j w_j */) {
  return {dvx * nx + dvy * ny, -dvx * ny + dvy * nx - spinSum};
}

// Computes this step's contact forces and torques into s.p.fx/fy/tq (zeroed first), and the
// contact virial into nl.virialX/Y.
// If `previousValid`, the stored contacts are first advanced with the stored velocities and
// their power is added to `previous`; otherwise tangential springs are not advanced (first
// step after preparation or a change of law).
//
// rowReady(r), if given, runs once for each cell row r on the thread that finished it, as soon
// as the row's forces are complete and no pair still to be computed reads its positions or
// velocities: it may move the row's disks. A thread's rows after its first are ready while its
// pass goes on (in cache, without a barrier); each thread's first row after the one barrier.
// It runs inside the threaded region, so it may touch row r's disks only, must not start
// another force pass on its thread (the pass's per-row sums are reused per thread), and must
// not throw (a throwing member ends the process, thread_team.h).
using RowReady = std::function<void(int row)>;

// The cell rows member t of a team of T takes in the force pass (and in the integrator, so
// that each row stays in one core's cache): contiguous shares, the calling thread (t = 0)
// taking the top one. The explicit step's calling thread moves the top wall's grains after
// the region; they are then in its own cache.
inline ThreadTeam::Share rowShare(int rows, int t, int T) {
  return ThreadTeam::share(rows, T - 1 - t, T);
}
// How the pass walks the pairs (contacts.cc): disk by disk, fastest while the branch
// predictor learns which pairs touch, or over a list of the pairs that touch or soon may
// (near_pairs.h), for more pairs than a predictor holds. Both give the same bits, so
// Automatic chooses per thread, by the pairs of its rows (listed from kListedPassPairs:
// docs/benchmarks.md "Near pairs"); tests and benchmarks may force one.
enum class PairPass { Automatic, PerDisk, Listed };
inline constexpr size_t kListedPassPairs = 18000;
// Without friction the per-disk kernel has no sliding branch, and its predictor holds more.
inline constexpr size_t kListedPassPairsFrictionless = 25000;
void computeContactForces(State& s, NeighborList& nl, const ContactLaw& law, double dt,
                          bool previousValid, ContactPower& previous, int threads,
                          const RowReady* rowReady = nullptr, PairPass pass = PairPass::Automatic);

// Power of the contacts as stored (the last step) with the current velocities: the same
// numbers the next force pass will add to `previous`.
ContactPower storedContactPower(const State& s, const NeighborList& nl, const ContactLaw& law);

}  // namespace shearlab
