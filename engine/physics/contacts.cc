#include "engine/physics/contacts.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/physics/thread_team.h"

namespace shearlab {
namespace {

struct Kernel {
  const double *x, *y, *R, *vx, *vy, *w;
  double *fx, *fy, *tq;
  double *carryX, *carryY, *carryT;
  const int32_t *start, *split;
  PairState* pairs;
  double* xi;
  double Lx, kn, kt, mu, dt;
  // Lees-Edwards image one box up: x shift, height, velocity (all 0 with walls).
  double shift, H, imageVx, imageVy;
};

// A cell row's pairs write the row's own forces (fx) and, for partners in the row above, that
// row's carry arrays. No two rows write the same memory, so rows run in any order on any
// number of threads, and every force is summed in the same order: results do not depend on
// the thread count.
//
// Per pair, in the order of docs/physics.md: the stored contact's power and spring update with
// the previous step's velocities (Lagged), then the new overlap, cap and forces. Everything
// lives in local restrict pointers so that the compiler keeps them in registers.
template <bool Friction, bool Lagged>
void contactRow(const Kernel& K, int32_t begin, int32_t end, ContactPower& rowPower) {
  const double* __restrict x = K.x;
  const double* __restrict y = K.y;
  const double* __restrict R = K.R;
  const double* __restrict vx = K.vx;
  const double* __restrict vy = K.vy;
  const double* __restrict w = K.w;
  double* __restrict fx = K.fx;
  double* __restrict fy = K.fy;
  double* __restrict tq = K.tq;
  double* __restrict cx = K.carryX;
  double* __restrict cy = K.carryY;
  double* __restrict ct = K.carryT;
  PairState* __restrict pairs = K.pairs;
  double* __restrict xis = K.xi;
  const double Lx = K.Lx, kn = K.kn, kt = K.kt, mu = K.mu, dt = K.dt;
  const double shift = K.shift, H = K.H, imageVx = K.imageVx, imageVy = K.imageVy;
  double pNormal = 0, pSliding = 0, pRolling = 0;  // local: neighbouring rows' sums share lines

  for (int32_t i = begin; i < end; ++i) {
    fx[i] = 0, fy[i] = 0;
    if (Friction) tq[i] = 0;
  }
  for (int32_t i = begin; i < end; ++i) {
    const double xi0 = x[i], yi0 = y[i], Ri = R[i];
    const double vxi = vx[i], vyi = vy[i];
    const double spinI = Friction ? Ri * w[i] : 0.0;
    double fxi = 0, fyi = 0, tqi = 0;
    auto pairForce = [&](int32_t k, double* __restrict px, double* __restrict py,
                         double* __restrict pt) {
      PairState& pk = pairs[k];
      const int32_t j = pk.partner;
      const double Rj = R[j];
      const double fnOld = pk.fn;
      double xik = Friction && fnOld > 0 ? xis[k] : 0.0;  // new contacts start from zero
      if (Lagged && fnOld > 0) {
        double dvx = vx[j] - vxi, dvy = vy[j] - vyi;
        if (pk.imageY) dvx += pk.imageY * imageVx, dvy += pk.imageY * imageVy;
        const auto u = relativeVelocity(dvx, dvy, pk.nx, pk.ny, Friction ? Rj * w[j] + spinI : 0.0);
        pNormal -= u.normal * fnOld;
        if (Friction) {
          const double p = kt * xik * u.tangential;  // -u_T f_T with f_T = -k_t xi
          if (pk.sliding)
            pSliding += p;
          else
            pRolling += p;
          xik += u.tangential * dt;
        }
      }
      double dx = x[j] - xi0;
      double dy = y[j] - yi0;
      if (pk.image) dx += pk.image * Lx;  // rare: only pairs across the periodic seam
      if (pk.imageY) dx += pk.imageY * shift, dy += pk.imageY * H;  // Lees-Edwards seam
      const double rc = Ri + Rj;
      const double r2 = dx * dx + dy * dy;
      if (r2 >= rc * rc) {
        if (fnOld > 0) {  // separated: history erased (untouched pairs stay clean in cache)
          pk.fn = 0;
          if (Friction) xis[k] = 0, pk.sliding = 0;
        }
        return;
      }
      const double dist = std::sqrt(r2);
      const double inv = 1.0 / dist;
      const double nxk = dx * inv, nyk = dy * inv;
      const double fN = kn * (rc - dist);
      double fT = 0;
      if (Friction) {
        fT = -kt * xik;
        const double cap = mu * fN;
        const bool slide = std::abs(fT) > cap;
        if (slide) {
          fT = std::copysign(cap, fT);
          xik = -fT / kt;
        }
        xis[k] = xik;
        pk.sliding = slide;
      }
      pk.fn = fN;
      pk.nx = nxk;
      pk.ny = nyk;
      const double Fx = fN * nxk - fT * nyk;  // force on j from i: f_N n + f_T t
      const double Fy = fN * nyk + fT * nxk;
      px[j] += Fx;
      py[j] += Fy;
      fxi -= Fx;
      fyi -= Fy;
      if (Friction) {
        pt[j] -= Rj * fT;
        tqi -= Ri * fT;
      }
    };
    const int32_t mid = K.split[i], last = K.start[i + 1];
    for (int32_t k = K.start[i]; k < mid; ++k) pairForce(k, fx, fy, tq);
    for (int32_t k = mid; k < last; ++k) pairForce(k, cx, cy, ct);
    fx[i] += fxi;
    fy[i] += fyi;
    if (Friction) tq[i] += tqi;
  }
  rowPower.normal = pNormal;
  rowPower.sliding = pSliding;
  rowPower.rolling = pRolling;
}

template <bool Friction>
void gatherRow(const Kernel& K, int32_t begin, int32_t end) {
  for (int32_t i = begin; i < end; ++i) {
    K.fx[i] += K.carryX[i], K.carryX[i] = 0;
    K.fy[i] += K.carryY[i], K.carryY[i] = 0;
    if (Friction) K.tq[i] += K.carryT[i], K.carryT[i] = 0;
  }
}

template <bool Friction>
void computeT(State& s, NeighborList& nl, const ContactLaw& law, double dt, bool previousValid,
              ContactPower& previous, int threads, const RowReady* rowReady) {
  Particles& p = s.p;
  const size_t n = p.size();
  if (nl.carryX.size() != n) {  // e.g. restored from a checkpoint
    nl.carryX.assign(n, 0.0);
    nl.carryY.assign(n, 0.0);
    nl.carryT.assign(n, 0.0);
  }
  const Kernel K{p.x.data(),
                 p.y.data(),
                 p.R.data(),
                 p.vx.data(),
                 p.vy.data(),
                 p.w.data(),
                 p.fx.data(),
                 p.fy.data(),
                 p.tq.data(),
                 nl.carryX.data(),
                 nl.carryY.data(),
                 nl.carryT.data(),
                 nl.start.data(),
                 nl.split.data(),
                 nl.pairs.data(),
                 Friction ? nl.xi.data() : nullptr,
                 s.Lx,
                 law.kn,
                 law.kt,
                 law.mu,
                 dt,
                 nl.periodicY ? s.walls.topShift : 0.0,
                 nl.periodicY ? s.walls.gap() : 0.0,
                 nl.periodicY ? s.walls.topVx : 0.0,
                 nl.periodicY ? s.walls.topVy : 0.0};
  const int rows = static_cast<int>(nl.rows());
  // Reused from step to step. A local reference: a lambda would see each thread's own copy
  // of the thread_local itself.
  thread_local std::vector<ContactPower> reused;
  std::vector<ContactPower>& rowPower = reused;
  rowPower.assign(rows, ContactPower{});
  // Each thread takes a contiguous chunk of rows. A row's forces are complete once its own
  // pairs and those of the row below are done: gather it at once (while it is in cache) when
  // the same thread did the row below, the chunk's first row after the barrier. A row's
  // positions and velocities are read by its own pairs and the row below's only (a
  // Lees-Edwards top row's pairs read row 0, the first of a chunk), so a gathered row is ready.
  auto rowFn = previousValid ? contactRow<Friction, true> : contactRow<Friction, false>;
  ThreadTeam::run(threads, [&](int t, int T) {
    const auto [first, last] = rowShare(rows, t, T);
    for (int r = first; r < last; ++r) {
      rowFn(K, nl.rowStart[r], nl.rowStart[r + 1], rowPower[r]);
      if (r == first) continue;
      gatherRow<Friction>(K, nl.rowStart[r], nl.rowStart[r + 1]);
      if (rowReady) (*rowReady)(r);
    }
    ThreadTeam::sync();
    if (first < last) {
      gatherRow<Friction>(K, nl.rowStart[first], nl.rowStart[first + 1]);
      if (rowReady) (*rowReady)(first);
    }
  });
  for (const auto& rp : rowPower) previous += rp;  // fixed order: thread-count independent
}

}  // namespace

void computeContactForces(State& s, NeighborList& nl, const ContactLaw& law, double dt,
                          bool previousValid, ContactPower& previous, int threads,
                          const RowReady* rowReady) {
  if (law.friction())
    computeT<true>(s, nl, law, dt, previousValid, previous, threads, rowReady);
  else
    computeT<false>(s, nl, law, dt, previousValid, previous, threads, rowReady);
}

ContactPower storedContactPower(const State& s, const NeighborList& nl, const ContactLaw& law) {
  ContactPower power;
  const Particles& p = s.p;
  const bool friction = law.friction() && !nl.xi.empty();
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      if (pk.fn <= 0) continue;
      const int32_t j = pk.partner;
      const double spin = friction ? p.R[i] * p.w[i] + p.R[j] * p.w[j] : 0.0;
      double dvx = p.vx[j] - p.vx[i], dvy = p.vy[j] - p.vy[i];
      if (pk.imageY) dvx += pk.imageY * s.walls.topVx, dvy += pk.imageY * s.walls.topVy;
      const auto u = relativeVelocity(dvx, dvy, pk.nx, pk.ny, spin);
      power.normal -= u.normal * pk.fn;
      if (friction) {
        const double pt = law.kt * nl.xi[k] * u.tangential;
        (pk.sliding ? power.sliding : power.rolling) += pt;
      }
    }
  return power;
}

}  // namespace shearlab
