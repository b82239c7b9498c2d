#include "engine/physics/contacts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "engine/physics/thread_team.h"

namespace shearlab {
namespace {

struct Kernel {
  const double *x, *y, *R, *vx, *vy, *w;
  double *fx, *fy, *tq;
  double *carryX, *carryY, *carryT;
  const int32_t *start, *split, *owner;
  PairState* pairs;
  double* xi;
  double Lx, kn, kt, mu, dt;
  double minusInverseKt;  // -1 / k_t: a sliding spring's stretch multiplies (a division costs)
  // Lees-Edwards image one box up: x shift, height, velocity (all 0 with walls).
  double shift, H, imageVx, imageVy;
};

// a if `pick`, else b, through integer masks: GCC turns a ternary on doubles into a jump.
inline double select(bool pick, double a, double b) {
  uint64_t ua, ub;
  std::memcpy(&ua, &a, sizeof ua);
  std::memcpy(&ub, &b, sizeof ub);
  const uint64_t mask = -static_cast<uint64_t>(pick);
  const uint64_t r = (ua & mask) | (ub & ~mask);
  double out;
  std::memcpy(&out, &r, sizeof out);
  return out;
}

// a where mask is all ones, b where it is zero: a pointer chosen without a jump.
inline double* pick(uintptr_t mask, double* a, double* b) {
  return reinterpret_cast<double*>((reinterpret_cast<uintptr_t>(a) & mask) |
                                   (reinterpret_cast<uintptr_t>(b) & ~mask));
}

// The disk i of a pair: read once per disk by the per-disk kernel, once per near pair by the
// listed one.
struct Owner {
  double x, y, R, vx, vy, spin;  // spin: R w (friction only)
};

// The force on j from i, f_N n + f_T t, and f_T (for the torques); j and R_j, already in
// registers (the kernels' stores may alias the arrays, so they would be loaded again).
struct PairForce {
  double x, y, tangential;
  int32_t partner;
  double partnerR;
  double separationY;  // y_j - y_i through the pair's image: its lever arm in the virial
};

// What a row's pairs add up besides the forces (local to its kernel: neighbouring rows' sums
// share cache lines).
struct RowSums {
  ContactPower power;
  double virialX = 0, virialY = 0;  // sum of r_y F over the row's contacts
};

// One pair's contact law, in the order of docs/physics.md: the stored contact's power and
// spring update with the previous step's velocities (Lagged), then the new overlap, cap and
// forces. Returns false when the pair does not touch (its history then erased). Branchless:
// the sliding/rolling outcome (a coin toss in a large system) through arithmetic and
// selects, for the listed kernel; the per-disk kernel branches, which a small system's
// predictor learns. Both outcomes give the same bits (a select of the same two values).
template <bool Friction, bool Lagged, bool Branchless>
__attribute__((always_inline)) inline bool pairLaw(const Kernel& K, int32_t k, const Owner& o,
                                                   RowSums& sums, PairForce& f) {
  PairState& __restrict pk = K.pairs[k];
  const double* __restrict x = K.x;
  const double* __restrict y = K.y;
  const double* __restrict vx = K.vx;
  const double* __restrict vy = K.vy;
  const double* __restrict w = K.w;
  double* __restrict xis = K.xi;
  const int32_t j = pk.partner;
  const double Rj = K.R[j];
  const double fnOld = pk.fn;
  double xik = Friction && fnOld > 0 ? xis[k] : 0.0;  // new contacts start from zero
  if (Lagged && fnOld > 0) {
    double dvx = vx[j] - o.vx, dvy = vy[j] - o.vy;
    if (pk.imageY) dvx += pk.imageY * K.imageVx, dvy += pk.imageY * K.imageVy;
    const auto u = relativeVelocity(dvx, dvy, pk.nx, pk.ny, Friction ? Rj * w[j] + o.spin : 0.0);
    sums.power.normal -= u.normal * fnOld;
    if (Friction) {
      const double p = K.kt * xik * u.tangential;  // -u_T f_T with f_T = -k_t xi
      if (Branchless) {
        // 0 or 1: both products exact. An infinite p (a disk's non-finite velocity, which the
        // guards name first) also puts inf * 0 = NaN in the other sum; a select would not, for
        // 1.9% more instructions per step at 16,000 disks (callgrind).
        const double sliding = pk.sliding;
        sums.power.sliding += p * sliding;
        sums.power.rolling += p * (1.0 - sliding);
      } else if (pk.sliding) {
        sums.power.sliding += p;
      } else {
        sums.power.rolling += p;
      }
      xik += u.tangential * K.dt;
    }
  }
  double dx = x[j] - o.x;
  double dy = y[j] - o.y;
  if (pk.image) dx += pk.image * K.Lx;  // rare: only pairs across the periodic seam
  if (pk.imageY) dx += pk.imageY * K.shift, dy += pk.imageY * K.H;  // Lees-Edwards seam
  const double rc = o.R + Rj;
  const double r2 = dx * dx + dy * dy;
  if (r2 >= rc * rc) {
    if (fnOld > 0) {  // separated: history erased (untouched pairs stay clean in cache)
      pk.fn = 0;
      if (Friction) xis[k] = 0, pk.sliding = 0;
    }
    return false;
  }
  const double dist = std::sqrt(r2);
  const double inv = 1.0 / dist;
  const double nxk = dx * inv, nyk = dy * inv;
  const double fN = K.kn * (rc - dist);
  double fT = 0;
  if (Friction) {
    const double spring = -K.kt * xik;
    const double cap = K.mu * fN;
    const bool slide = std::abs(spring) > cap;
    if (Branchless) {
      fT = std::min(std::max(spring, -cap), cap);
      xik = select(slide, fT * K.minusInverseKt, xik);
    } else {
      fT = spring;
      if (slide) {
        fT = std::copysign(cap, fT);
        xik = fT * K.minusInverseKt;
      }
    }
    xis[k] = xik;
    pk.sliding = slide;
  }
  pk.fn = fN;
  pk.nx = nxk;
  pk.ny = nyk;
  f = {fN * nxk - fT * nyk, fN * nyk + fT * nxk, fT, j, Rj, dy};
  return true;
}

// A cell row's pairs write the row's own forces (fx) and, for partners in the row above, that
// row's carry arrays. No two rows write the same memory, so rows run in any order on any
// number of threads, and every force is summed in the same order: results do not depend on
// the thread count. Both kernels visit a row's pairs in ascending order, skip only those the
// contact law leaves alone, and make the same updates for each in the same order: they give
// the same bits (for finite values; compiled without contracting a * b + c into an fma, which
// the two inlined copies of the law might do differently: engine/CMakeLists.txt).

// The per-disk kernel: for each disk, its pairs in its own row, then those in the row above.
// Whether a pair touches, and how many pairs a disk has, are branches that follow the contact
// network; a branch predictor learns them up to ~10,000 pairs (docs/benchmarks.md "What the
// jump is"), and then this kernel is the fastest: in the step, up to ~18,000 ("Near
// pairs").
template <bool Friction, bool Lagged, bool Virial>
void perDiskRow(const Kernel K, int32_t begin, int32_t end, RowSums& rowSums) {
  RowSums sums;
  double* __restrict fx = K.fx;
  double* __restrict fy = K.fy;
  double* __restrict tq = K.tq;
  for (int32_t i = begin; i < end; ++i) {
    fx[i] = 0, fy[i] = 0;
    if (Friction) tq[i] = 0;
  }
  for (int32_t i = begin; i < end; ++i) {
    const Owner o{K.x[i], K.y[i], K.R[i], K.vx[i], K.vy[i], Friction ? K.R[i] * K.w[i] : 0.0};
    auto pairs = [&](int32_t from, int32_t to, double* __restrict px, double* __restrict py,
                     double* __restrict pt) {
      for (int32_t k = from; k < to; ++k) {
        PairForce f;
        if (!pairLaw<Friction, Lagged, false>(K, k, o, sums, f)) continue;
        const int32_t j = f.partner;
        px[j] += f.x, py[j] += f.y;
        fx[i] -= f.x, fy[i] -= f.y;
        if (Virial) sums.virialX += f.separationY * f.x, sums.virialY += f.separationY * f.y;
        if (Friction) pt[j] -= f.partnerR * f.tangential, tq[i] -= o.R * f.tangential;
      }
    };
    pairs(K.start[i], K.split[i], fx, fy, tq);
    pairs(K.split[i], K.start[i + 1], K.carryX, K.carryY, K.carryT);
  }
  rowSums = sums;
}

// The listed kernel, for systems too large for the predictor to learn: the contact law on
// the row's near pairs (near_pairs.h: those that touch or may soon), its sliding outcome
// without branches; there the branch on touching nearly always says "in contact".
template <bool Friction, bool Lagged, bool Virial>
void listedRow(const Kernel K, int32_t begin, int32_t end, RowSums& rowSums,
               const int32_t* __restrict listed, int32_t n) {
  RowSums sums;
  double* __restrict fx = K.fx;
  double* __restrict fy = K.fy;
  double* __restrict tq = K.tq;
  const double* __restrict x = K.x;
  const double* __restrict y = K.y;
  const double* __restrict R = K.R;
  const int32_t* __restrict owner = K.owner;
  for (int32_t i = begin; i < end; ++i) {
    fx[i] = 0, fy[i] = 0;
    if (Friction) tq[i] = 0;
  }
  for (int32_t a = 0; a < n; ++a) {
    const int32_t k = listed[a];
    const int32_t i = owner[k];
    const Owner o{x[i], y[i], R[i], K.vx[i], K.vy[i], Friction ? R[i] * K.w[i] : 0.0};
    PairForce f;
    if (!pairLaw<Friction, Lagged, true>(K, k, o, sums, f)) continue;
    const int32_t j = f.partner;
    // j in the row above: its forces go to the carry arrays. Picked through a mask, as a
    // branch it would be a coin toss per pair. Not __restrict: px may be fx itself (GCC made
    // the same code with it, 1.30186e9 instructions at 16,000 disks either way).
    const uintptr_t carried = -static_cast<uintptr_t>(k >= K.split[i]);
    double* px = pick(carried, K.carryX, fx);
    double* py = pick(carried, K.carryY, fy);
    double* pt = pick(carried, K.carryT, tq);
    px[j] += f.x, py[j] += f.y;
    fx[i] -= f.x, fy[i] -= f.y;
    if (Virial) sums.virialX += f.separationY * f.x, sums.virialY += f.separationY * f.y;
    if (Friction) pt[j] -= f.partnerR * f.tangential, tq[i] -= o.R * f.tangential;
  }
  rowSums = sums;
}

template <bool Friction>
void gatherRow(const Kernel& K, int32_t begin, int32_t end) {
  for (int32_t i = begin; i < end; ++i) {
    K.fx[i] += K.carryX[i], K.carryX[i] = 0;
    K.fy[i] += K.carryY[i], K.carryY[i] = 0;
    if (Friction) K.tq[i] += K.carryT[i], K.carryT[i] = 0;
  }
}

// The state the near pairs are listed and checked against; counts this force pass.
NearPairsFrame nearPairsFrame(const State& s, NeighborList& nl, const Kernel& K) {
  NearPairsFrame f;
  f.x = s.p.x.data(), f.y = s.p.y.data(), f.R = s.p.R.data();
  f.pairs = nl.pairs.data();
  f.start = nl.start.data(), f.owner = nl.owner.data(), f.rowStart = nl.rowStart.data();
  f.rows = static_cast<int>(nl.rows());
  f.periodicY = nl.periodicY;
  f.Lx = s.Lx;
  f.shift = K.shift, f.H = K.H;
  f.strain = s.strain;
  f.maxContactDistance = nl.maxContactDistance;
  f.pass = nl.forcePasses++;
  return f;
}

template <bool Friction>
void computeT(State& s, NeighborList& nl, const ContactLaw& law, double dt, bool previousValid,
              ContactPower& previous, int threads, const RowReady* rowReady, PairPass pass) {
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
                 nl.owner.data(),
                 nl.pairs.data(),
                 Friction ? nl.xi.data() : nullptr,
                 s.Lx,
                 law.kn,
                 law.kt,
                 law.mu,
                 dt,
                 Friction ? -1.0 / law.kt : 0.0,
                 nl.periodicY ? s.walls.topShift : 0.0,
                 nl.periodicY ? s.walls.gap() : 0.0,
                 nl.periodicY ? s.walls.topVx : 0.0,
                 nl.periodicY ? s.walls.topVy : 0.0};
  const int rows = static_cast<int>(nl.rows());
  // Reused from step to step. A local reference: a lambda would see each thread's own copy
  // of the thread_local itself.
  thread_local std::vector<RowSums> reused;
  std::vector<RowSums>& rowSums = reused;
  rowSums.assign(rows, RowSums{});
  // Each thread takes a contiguous chunk of rows. A row's forces are complete once its own
  // pairs and those of the row below are done: gather it at once (while it is in cache) when
  // the same thread did the row below, the chunk's first row after the barrier. A row's
  // positions and velocities are read by its own pairs and the row below's only (a
  // Lees-Edwards top row's pairs read row 0, the first of a chunk), so a gathered row is ready.
  // The virial only where a boundary reads it (Lees-Edwards): 2% of a wall step's instructions.
  const bool virial = nl.periodicY;
  const auto perDisk =
      previousValid
          ? (virial ? perDiskRow<Friction, true, true> : perDiskRow<Friction, true, false>)
          : (virial ? perDiskRow<Friction, false, true> : perDiskRow<Friction, false, false>);
  const auto listed =
      previousValid
          ? (virial ? listedRow<Friction, true, true> : listedRow<Friction, true, false>)
          : (virial ? listedRow<Friction, false, true> : listedRow<Friction, false, false>);
  const NearPairsFrame frame = nearPairsFrame(s, nl, K);
  // One list per member (a team never has more members than threads asked for).
  const size_t members = static_cast<size_t>(std::max(threads, 1));
  if (nl.near.size() < members) nl.near.resize(members);
  ThreadTeam::run(threads, [&](int t, int T) {
    const auto [first, last] = rowShare(rows, t, T);
    // By this thread's pairs: both kernels give the same bits, so the choice is free to
    // follow what this core's branch predictor has to learn.
    const size_t chunkPairs =
        first < last ? nl.start[nl.rowStart[last]] - nl.start[nl.rowStart[first]] : 0;
    const bool listedChunk =
        pass == PairPass::Listed ||
        (pass == PairPass::Automatic &&
         chunkPairs >= (Friction ? kListedPassPairs : kListedPassPairsFrictionless));
    // Before the rows: it reads rows [first, last] and row 0, which no member moves until
    // its own pass over them (a chunk's first row only after the barrier).
    NearPairs& near = nl.near[t];
    if (listedChunk && first < last) near.update(frame, first, last, nl.builds, nl.skin);
    for (int r = first; r < last; ++r) {
      if (listedChunk) {
        const int32_t* rowNear = near.pairs.data() + near.rowBegin[r - first];
        listed(K, nl.rowStart[r], nl.rowStart[r + 1], rowSums[r], rowNear,
               near.rowBegin[r - first + 1] - near.rowBegin[r - first]);
      } else
        perDisk(K, nl.rowStart[r], nl.rowStart[r + 1], rowSums[r]);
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
  nl.virialX = nl.virialY = virial ? 0.0 : NAN;
  for (const RowSums& r : rowSums) {  // fixed order: thread-count independent
    previous += r.power;
    nl.virialX += r.virialX, nl.virialY += r.virialY;
  }
}

}  // namespace

void computeContactForces(State& s, NeighborList& nl, const ContactLaw& law, double dt,
                          bool previousValid, ContactPower& previous, int threads,
                          const RowReady* rowReady, PairPass pass) {
  if (law.friction())
    computeT<true>(s, nl, law, dt, previousValid, previous, threads, rowReady, pass);
  else
    computeT<false>(s, nl, law, dt, previousValid, previous, threads, rowReady, pass);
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
