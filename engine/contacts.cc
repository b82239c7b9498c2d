#include "contacts.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shearlab {
namespace {

struct Kernel {
  const double *x, *y, *R, *vx, *vy, *w;
  double *fx, *fy, *tq;
  const int32_t *start, *partner;
  const int8_t* image;
  double *fn, *nx, *ny, *xi;
  uint8_t* sliding;
  double Lx, kn, kt, mu, dt;
  bool previousValid;
};

// Pairs owned by the particles of one cell row write only to that row and the next one, so
// all even rows can run concurrently, then all odd rows. The order of additions into any
// particle's force is then fixed, whatever the thread count.
template <bool Friction>
void contactRow(const Kernel& K, int32_t begin, int32_t end, ContactPower& rowPower) {
  // Everything the loop reads lives in locals: stores through the force pointers could
  // otherwise alias the kernel's fields and force reloads on every pair.
  const double* __restrict x = K.x;
  const double* __restrict y = K.y;
  const double* __restrict R = K.R;
  const double* __restrict vx = K.vx;
  const double* __restrict vy = K.vy;
  const double* __restrict w = K.w;
  double* __restrict fx = K.fx;
  double* __restrict fy = K.fy;
  double* __restrict tq = K.tq;
  const int32_t* __restrict start = K.start;
  const int32_t* __restrict partner = K.partner;
  const int8_t* __restrict image = K.image;
  double* __restrict fn = K.fn;
  double* __restrict nx = K.nx;
  double* __restrict ny = K.ny;
  double* __restrict xi = K.xi;
  uint8_t* __restrict sliding = K.sliding;
  const double Lx = K.Lx, kn = K.kn, kt = K.kt, mu = K.mu, dt = K.dt;
  const bool previousValid = K.previousValid;
  double pNormal = 0, pSliding = 0, pRolling = 0;  // local: other rows' sums share cache lines

  for (int32_t i = begin; i < end; ++i) {
    const double xi0 = x[i], yi0 = y[i], Ri = R[i];
    const double vxi = vx[i], vyi = vy[i];
    const double spinI = Friction ? Ri * w[i] : 0.0;
    double fxi = 0, fyi = 0, tqi = 0;
    const int32_t kEnd = start[i + 1];
    for (int32_t k = start[i]; k < kEnd; ++k) {
      const int32_t j = partner[k];
      const double Rj = R[j];
      double xik = Friction ? xi[k] : 0.0;
      const double fnOld = fn[k];
      if (previousValid && fnOld > 0) {
        const auto u = relativeVelocity(vx[j] - vxi, vy[j] - vyi, nx[k], ny[k],
                                        Friction ? Rj * w[j] + spinI : 0.0);
        pNormal -= u.normal * fnOld;
        if (Friction) {
          const double p = kt * xik * u.tangential;  // -u_T f_T with f_T = -k_t xi
          if (sliding[k])
            pSliding += p;
          else
            pRolling += p;
          xik += u.tangential * dt;
        }
      }
      const double dx = x[j] - xi0 + image[k] * Lx;
      const double dy = y[j] - yi0;
      const double rc = Ri + Rj;
      const double r2 = dx * dx + dy * dy;
      if (r2 >= rc * rc) {
        fn[k] = 0;
        if (Friction) xi[k] = 0, sliding[k] = 0;  // separated: history erased
        continue;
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
        xi[k] = xik;
        sliding[k] = slide;
      }
      fn[k] = fN;
      nx[k] = nxk;
      ny[k] = nyk;
      const double Fx = fN * nxk - fT * nyk;  // force on j from i: f_N n + f_T t
      const double Fy = fN * nyk + fT * nxk;
      fx[j] += Fx;
      fy[j] += Fy;
      fxi -= Fx;
      fyi -= Fy;
      if (Friction) {
        tq[j] -= Rj * fT;
        tqi -= Ri * fT;
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    if (Friction) tq[i] += tqi;
  }
  rowPower.normal = pNormal;
  rowPower.sliding = pSliding;
  rowPower.rolling = pRolling;
}

template <bool Friction>
void computeT(State& s, NeighborList& nl, const ContactLaw& law, double dt, bool previousValid,
              ContactPower& previous, int threads) {
  Particles& p = s.p;
  Kernel K{p.x.data(),
           p.y.data(),
           p.R.data(),
           p.vx.data(),
           p.vy.data(),
           p.w.data(),
           p.fx.data(),
           p.fy.data(),
           p.tq.data(),
           nl.start.data(),
           nl.partner.data(),
           nl.image.data(),
           nl.contact.fn.data(),
           nl.contact.nx.data(),
           nl.contact.ny.data(),
           Friction ? nl.contact.xi.data() : nullptr,
           Friction ? nl.contact.sliding.data() : nullptr,
           s.Lx,
           law.kn,
           law.kt,
           law.mu,
           dt,
           previousValid};
  const int rows = static_cast<int>(nl.rows());
  const int32_t n = static_cast<int32_t>(p.size());
  std::vector<ContactPower> rowPower(rows);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
#pragma omp for schedule(static)
    for (int32_t i = 0; i < n; ++i) {
      K.fx[i] = 0;
      K.fy[i] = 0;
      if (Friction) K.tq[i] = 0;
    }
    for (int parity = 0; parity < 2; ++parity) {
#pragma omp for schedule(dynamic, 1)
      for (int r = parity; r < rows; r += 2)
        contactRow<Friction>(K, nl.rowStart[r], nl.rowStart[r + 1], rowPower[r]);
    }
  }
  for (const auto& rp : rowPower) previous += rp;  // fixed order: thread-count independent
}

}  // namespace

void computeContactForces(State& s, NeighborList& nl, const ContactLaw& law, double dt,
                          bool previousValid, ContactPower& previous, int threads) {
  if (law.friction())
    computeT<true>(s, nl, law, dt, previousValid, previous, threads);
  else
    computeT<false>(s, nl, law, dt, previousValid, previous, threads);
}

ContactPower storedContactPower(const State& s, const NeighborList& nl, const ContactLaw& law) {
  ContactPower power;
  const Particles& p = s.p;
  const bool friction = law.friction() && !nl.contact.xi.empty();
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      if (nl.contact.fn[k] <= 0) continue;
      const int32_t j = nl.partner[k];
      const double spin = friction ? p.R[i] * p.w[i] + p.R[j] * p.w[j] : 0.0;
      const auto u = relativeVelocity(p.vx[j] - p.vx[i], p.vy[j] - p.vy[i], nl.contact.nx[k],
                                      nl.contact.ny[k], spin);
      power.normal -= u.normal * nl.contact.fn[k];
      if (friction) {
        const double pt = law.kt * nl.contact.xi[k] * u.tangential;
        (nl.contact.sliding[k] ? power.sliding : power.rolling) += pt;
      }
    }
  return power;
}

}  // namespace shearlab
