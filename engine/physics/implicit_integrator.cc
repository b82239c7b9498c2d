#include "engine/physics/implicit_integrator.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "engine/physics/cg_kernels.h"
#include "engine/physics/disk_move.h"

namespace shearlab {

// Pairs closer than this gap (in D) at the start are candidates: a step may close them.
constexpr double kCandidateGap = 0.1;
// A round's carried residual departs from b - A u by rounding (~1e-15 of |b| per round): solves
// to a tighter tolerance than this recompute it.
constexpr double kCarriedResidualTolerance = 1e-10;

namespace {

using FreePair = OverdampedImplicit::FreePair;
using WallPair = OverdampedImplicit::WallPair;
// One unknown's entries in a contact's rows of B, for the Cholesky factorisation's assembly.
struct Row {
  int32_t dof;
  double normal, tangential;
};

// A pair's rows of B (see FreePair, WallPair), applied without storing them: the relative
// velocity of its contact point in the unknowns x, and a force (fn along n, ft along t) onto
// the unknowns y.
template <bool Rotation>
[[gnu::always_inline]] inline RelativeVelocity pairVelocity(const FreePair& c, const double* x) {
  const double spinSum = Rotation ? x[c.i + 2] + x[c.j + 2] : 0.0;
  return relativeVelocity(x[c.j] - x[c.i], x[c.j + 1] - x[c.i + 1], c.nx, c.ny, spinSum);
}
template <bool Rotation>
[[gnu::always_inline]] inline void addPairForce(const FreePair& c, double fn, double ft,
                                                double* y) {
  const double fx = c.nx * fn - c.ny * ft, fy = c.ny * fn + c.nx * ft;
  y[c.j] += fx, y[c.j + 1] += fy, y[c.i] -= fx, y[c.i + 1] -= fy;
  if (Rotation) y[c.j + 2] -= ft, y[c.i + 2] -= ft;
}
// The grain moves only with the top wall's height, and does not turn.
template <bool Rotation>
[[gnu::always_inline]] inline RelativeVelocity pairVelocity(const WallPair& c, const double* x) {
  const double wallVy = c.wall >= 0 ? x[c.wall] : 0.0;
  return relativeVelocity(c.side * x[c.disk], c.side * (x[c.disk + 1] - wallVy), c.nx, c.ny,
                          Rotation ? x[c.disk + 2] : 0.0);
}
template <bool Rotation>
[[gnu::always_inline]] inline void addPairForce(const WallPair& c, double fn, double ft,
                                                double* y) {
  const double fx = c.nx * fn - c.ny * ft, fy = c.ny * fn + c.nx * ft;
  y[c.disk] += c.side * fx, y[c.disk + 1] += c.side * fy;
  if (Rotation) y[c.disk + 2] -= ft;
  if (c.wall >= 0) y[c.wall] -= c.side * fy;
}
template <typename Pair>
RelativeVelocity pairVelocity(const Pair& c, const double* x, bool rotation) {
  return rotation ? pairVelocity<true>(c, x) : pairVelocity<false>(c, x);
}
template <typename Pair>
void addPairForce(const Pair& c, double fn, double ft, double* y, bool rotation) {
  rotation ? addPairForce<true>(c, fn, ft, y) : addPairForce<false>(c, fn, ft, y);
}
// The diagonal of the pair's share of dt K.
template <typename Pair>
void addPairDiagonal(const Pair& c, double* diag, bool rotation) {
  const double xx = c.knDt * c.nx * c.nx + c.ktDt * c.ny * c.ny;
  const double yy = c.knDt * c.ny * c.ny + c.ktDt * c.nx * c.nx;
  auto disk = [&](int32_t d) {
    diag[d] += xx, diag[d + 1] += yy;
    if (rotation) diag[d + 2] += c.ktDt;
  };
  if constexpr (std::is_same_v<Pair, FreePair>) {
    disk(c.i), disk(c.j);
  } else {
    disk(c.disk);
    if (c.wall >= 0) diag[c.wall] += yy;
  }
}
void appendDiskRows(int32_t dof, double side, double nx, double ny, bool rotation,
                    std::vector<Row>& rows) {
  rows.push_back({dof, side * nx, -side * ny});
  rows.push_back({dof + 1, side * ny, side * nx});
  if (rotation) rows.push_back({dof + 2, 0.0, -1.0});
}
void appendPairRows(const FreePair& c, bool rotation, std::vector<Row>& rows) {
  appendDiskRows(c.j, 1.0, c.nx, c.ny, rotation, rows);
  appendDiskRows(c.i, -1.0, c.nx, c.ny, rotation, rows);
}
void appendPairRows(const WallPair& c, bool rotation, std::vector<Row>& rows) {
  appendDiskRows(c.disk, c.side, c.nx, c.ny, rotation, rows);
  if (c.wall >= 0) rows.push_back({c.wall, -c.side * c.ny, -c.side * c.nx});
}

}  // namespace

// Each pair in touch at the start of the step, or close enough that the step may close it:
// its pair (free or with a wall grain), the relative velocity the known motions alone give, and
// its state at the start.
void OverdampedImplicit::collectContacts(const State& s, const NeighborList& nl,
                                         const StepInputs& in) {
  const Particles& p = s.p;
  const bool friction = in.law.friction() && nl.xi.size() == nl.pairs.size();
  const double kn = in.law.kn, kt = in.law.kt;
  contacts_.clear();
  freePairs_.clear();
  wallPairs_.clear();
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const PairState& pk = nl.pairs[k];
      const auto j = static_cast<size_t>(pk.partner);
      // Two wall grains: left out (only a top and a bottom grain, which never meet, would
      // move an unknown, the top wall's height).
      if (dof_[i] < 0 && dof_[j] < 0) continue;
      const double rc = p.R[i] + p.R[j];
      double nx = pk.nx, ny = pk.ny, fnLinear = pk.fn;
      if (pk.fn <= 0) {  // a gap: the force pass left no normal
        const double dx = p.x[j] - p.x[i] + pk.image * s.Lx, dy = p.y[j] - p.y[i];
        const double r = std::sqrt(dx * dx + dy * dy);
        if (r >= rc + kCandidateGap || r == 0) continue;
        nx = dx / r, ny = dy / r;
        fnLinear = kn * (rc - r);
      }
      const auto g = relativeVelocity(knownVx_[j] - knownVx_[i], knownVy_[j] - knownVy_[i], nx, ny,
                                      p.R[i] * knownW_[i] + p.R[j] * knownW_[j]);
      const bool touching = pk.fn > 0;
      const double xi = friction && touching ? nl.xi[k] : 0.0;
      Coulomb state = Coulomb::Stick;
      if (friction && touching && pk.sliding)
        state = xi > 0 ? Coulomb::SlidePositive : Coulomb::SlideNegative;
      Contact c{};
      c.gn = g.normal, c.gt = g.tangential;
      c.fnLinear = fnLinear;
      c.fn = pk.fn, c.ft = -kt * xi, c.xi = xi;
      c.fnEnd = pk.fn;
      c.touching = touching, c.fresh = !touching;
      c.coulomb = state;
      c.freePair = c.wallPair = -1;
      if (dof_[i] >= 0 && dof_[j] >= 0) {
        c.freePair = static_cast<int32_t>(freePairs_.size());
        freePairs_.push_back({dof_[i], dof_[j], nx, ny, 0.0, 0.0});
      } else {
        const size_t disk = dof_[j] >= 0 ? j : i, grain = disk == j ? i : j;
        const bool wallSolved =
            wallDof_ >= 0 && p.kind[grain] == static_cast<uint8_t>(Kind::TopWall);
        c.wallPair = static_cast<int32_t>(wallPairs_.size());
        wallPairs_.push_back(
            {dof_[disk], wallSolved ? wallDof_ : -1, disk == j ? 1.0 : -1.0, nx, ny, 0.0, 0.0});
      }
      contacts_.push_back(c);
    }
}

void OverdampedImplicit::applyContactStates(const StepInputs& in, bool updateResidual) {
  if (!updateResidual) b_ = forces_;
  touchingFreePairs_.clear();
  touchingWallPairs_.clear();
  diag_ = drag_;
  const double knDt = in.law.kn * in.dt, ktDt = in.law.kt * in.dt, mu = in.law.mu;
  const bool friction = in.law.friction();
  for (Contact& c : contacts_) {
    // Force changes over the step that the state fixes, and the stiffnesses it leaves.
    double dfn = 0, dft = 0;
    const double lastKnDt = c.knDt, lastKtDt = c.ktDt, lastDfn = c.dfn, lastDft = c.dft;
    c.knDt = c.ktDt = 0;
    if (!c.touching) {  // open at the end: whatever the force pass found goes
      dfn = -c.fn, dft = -c.ft;
    } else {
      c.knDt = knDt;
      dfn = c.fnLinear - c.fn - knDt * c.gn;  // a closing gap's spring starts from its gap
      if (!friction || c.fresh) {
        dft = -c.ft;  // the force pass starts a new contact's spring at zero
      } else if (c.coulomb == Coulomb::Stick) {
        c.ktDt = ktDt;
        dft = -ktDt * c.gt;
      } else {
        dft = (c.coulomb == Coulomb::SlidePositive ? -mu : mu) * std::max(0.0, c.fnEnd) - c.ft;
      }
    }
    c.dfn = dfn, c.dft = dft;
    // b, and r = b - A u by the changes alone (u the last solve's; A u's share of this contact,
    // B^T diag(kn dt, kt dt) B u); K holds those in touch at the end, in contacts_' order.
    auto apply = [&](const auto& pair, auto& touching) {
      if (!updateResidual) {
        addPairForce(pair, dfn, dft, b_.data(), friction_);
      } else if (dfn != lastDfn || dft != lastDft || c.knDt != lastKnDt || c.ktDt != lastKtDt) {
        addPairForce(pair, dfn - lastDfn, dft - lastDft, b_.data(), friction_);
        addPairForce(pair, dfn - lastDfn - (c.knDt - lastKnDt) * c.solvedUn,
                     dft - lastDft - (c.ktDt - lastKtDt) * c.solvedUt, r_.data(), friction_);
      }
      if (c.knDt == 0) return;
      touching.push_back(pair);
      touching.back().knDt = c.knDt, touching.back().ktDt = c.ktDt;
      addPairDiagonal(touching.back(), diag_.data(), friction_);
    };
    if (c.freePair >= 0)
      apply(freePairs_[c.freePair], touchingFreePairs_);
    else
      apply(wallPairs_[c.wallPair], touchingWallPairs_);
  }
}

// The force pass's own tests, taken at the end of the step, so that the next force pass
// finds every contact in the state the step assumed: a pair touches if its spring is
// compressed at the end (a gap that closes, a contact that does not open); a sticking contact
// slides if its spring at the end, xi + u_T dt, would pull harder than mu f_N; a sliding one
// sticks if its slip reverses. Each state switches at most once per step: a contact held
// exactly at the cap would otherwise flip for ever (sticking, its spring pulls past the cap;
// sliding, its slip reverses); it keeps its second state, and the next force pass settles it.
OverdampedImplicit::StateUpdate OverdampedImplicit::updateContactStates(const StepInputs& in) {
  StateUpdate update;
  for (Contact& c : contacts_) {
    const RelativeVelocity g = c.freePair >= 0
                                   ? pairVelocity(freePairs_[c.freePair], u_.data(), friction_)
                                   : pairVelocity(wallPairs_[c.wallPair], u_.data(), friction_);
    c.solvedUn = g.normal, c.solvedUt = g.tangential;
    const double un = c.gn + g.normal, ut = c.gt + g.tangential;
    c.fnEnd = c.fnLinear - in.law.kn * in.dt * un;
    bool contradicted = false;
    if (c.touching != (c.fnEnd > 0)) {
      contradicted = true;
      if (!c.switchedNormal) {
        c.touching = !c.touching;
        c.switchedNormal = true;
        ++update.switched;
      }
    }
    if (in.law.friction() && c.touching && !c.fresh) {
      Coulomb next = c.coulomb;
      if (c.coulomb == Coulomb::Stick) {
        const double xiEnd = c.xi + ut * in.dt;
        if (in.law.kt * std::abs(xiEnd) > in.law.mu * std::max(0.0, c.fnEnd) * (1 + 1e-12))
          next = xiEnd > 0 ? Coulomb::SlidePositive : Coulomb::SlideNegative;
      } else if (ut != 0 && (c.coulomb == Coulomb::SlidePositive) != (ut > 0)) {
        next = Coulomb::Stick;
      }
      if (next != c.coulomb) {
        contradicted = true;
        if (!c.switchedCoulomb) {
          c.coulomb = next;
          c.switchedCoulomb = true;
          ++update.switched;
        }
      }
    }
    update.contradicted += contradicted;
  }
  return update;
}

// Each pair in touch: the relative velocity of its contact point along n and t, and its force
// back (rotation unknowns R domega, one tangential row per disk).
template <bool Rotation>
void OverdampedImplicit::applyPairs(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  auto apply = [&](const auto& pairs) {
    for (const auto& c : pairs) {
      const RelativeVelocity g = pairVelocity<Rotation>(c, x.data());
      addPairForce<Rotation>(c, c.knDt * g.normal, c.ktDt * g.tangential, y.data());
    }
  };
  apply(touchingFreePairs_);
  apply(touchingWallPairs_);
}

void OverdampedImplicit::applyOperator(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y = drag_.cwiseProduct(x);
  if (friction_)
    applyPairs<true>(x, y);
  else
    applyPairs<false>(x, y);
}

void OverdampedImplicit::solveConjugateGradient(const Eigen::VectorXd* guess, double tolerance) {
  // Jacobi-preconditioned CG, from the last step's velocities or the last round's solution.
  const Eigen::VectorXd invDiag = diag_.cwiseInverse();
  const auto m = static_cast<size_t>(b_.size());
  const double bNorm = b_.norm();
  Eigen::VectorXd q(b_.size());
  if (guess) {
    u_ = *guess;
    applyOperator(u_, q);
    r_ = b_ - q;
  }
  Eigen::VectorXd& r = r_;
  Eigen::VectorXd d = invDiag.cwiseProduct(r);
  const CgKernels& kernels = cgKernels();
  double rr = kernels.dot(r.data(), r.data(), m), rz = kernels.dot(r.data(), d.data(), m);
  const double target2 = tolerance * tolerance * bNorm * bNorm;
  const int64_t maxIterations = std::max<int64_t>(100, 4 * b_.size());
  int64_t it = 0;
  while (rr > target2 && it < maxIterations) {
    applyOperator(d, q);
    const double alpha = rz / kernels.dot(d.data(), q.data(), m);
    const CgResidualSums sums =
        kernels.advance(alpha, d.data(), q.data(), invDiag.data(), u_.data(), r.data(), m);
    rr = sums.rr;
    ++it;
    if (rr <= target2) break;
    kernels.newDirection(sums.rz / rz, invDiag.data(), r.data(), d.data(), m);
    rz = sums.rz;
  }
  stats_.iterations = it;
  stats_.residual = bNorm > 0 ? std::sqrt(rr) / bNorm : 0.0;
}

void OverdampedImplicit::solveCholesky() {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(drag_.size() + 36 * contacts_.size());
  for (Eigen::Index a = 0; a < drag_.size(); ++a) triplets.emplace_back(a, a, drag_[a]);
  std::vector<Row> rows;
  for (const Contact& c : contacts_) {
    rows.clear();
    if (c.freePair >= 0)
      appendPairRows(freePairs_[c.freePair], friction_, rows);
    else
      appendPairRows(wallPairs_[c.wallPair], friction_, rows);
    for (const Row& r : rows)
      for (const Row& t : rows) {
        const double v = c.knDt * r.normal * t.normal + c.ktDt * r.tangential * t.tangential;
        if (v != 0) triplets.emplace_back(r.dof, t.dof, v);
      }
  }
  Eigen::SparseMatrix<double> A(drag_.size(), drag_.size());
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(A);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error("implicit step: the Cholesky factorisation failed");
  u_ = llt.solve(b_);
  stats_.iterations = 0;
  const double bNorm = b_.norm();
  stats_.residual = bNorm > 0 ? (b_ - A * u_).norm() / bNorm : 0.0;
}

double toleranceOfStep(double tolerance, double stepOverContactTime) {
  const double scale = std::clamp(stepOverContactTime, 1.0, kImplicitToleranceGrowth);
  return std::min(kImplicitLoosestTolerance, tolerance * scale);
}

void OverdampedImplicit::solveOnce(const Eigen::VectorXd* guess, double tolerance) {
  if (settings_.kind == ImplicitSolverKind::Cholesky)
    solveCholesky();
  else
    solveConjugateGradient(guess, tolerance);
}

StepRecord OverdampedImplicit::step(State& s, NeighborList& nl, Boundary* boundary,
                                    const StepInputs& in) {
  if (nl.periodicY) throw std::logic_error("the implicit step does not handle Lees-Edwards images");
  StepRecord rec;
  rec.gap = s.walls.gap();
  const double lastTopVy = s.walls.topVy;
  computeContactForces(s, nl, in.law, laggedDt(in), in.previousValid, rec.previousContacts,
                       in.threads, nullptr, in.pairPass);
  const AffineFlow flow = applyBoundary(s, boundary, in, rec);  // the explicit wall, for now

  Particles& p = s.p;
  const size_t n = p.size();
  const bool friction = in.law.friction() && nl.xi.size() == nl.pairs.size();
  const int per = friction ? 3 : 2;
  friction_ = friction;
  const double cd = translationalDrag(), wa = flow.omega();
  dof_.assign(n, -1);
  knownVx_.resize(n), knownVy_.resize(n), knownW_.resize(n);
  int32_t m = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t kind = p.kind[i];
    if (kind == static_cast<uint8_t>(Kind::Free)) {
      dof_[i] = m, m += per;
      knownVx_[i] = flow.vx(p.y[i]), knownVy_[i] = flow.vy(p.y[i]), knownW_[i] = wa;
    } else if (kind == static_cast<uint8_t>(Kind::TopWall)) {
      knownVx_[i] = s.walls.topVx, knownVy_[i] = s.walls.topVy, knownW_[i] = 0;
    } else {
      knownVx_[i] = knownVy_[i] = knownW_[i] = 0;
    }
  }
  const bool implicitWall = boundary && !in.affineDilation && !in.holdTopWall;
  wallDof_ = implicitWall ? m++ : -1;
  if (implicitWall)
    for (size_t i = 0; i < n; ++i)
      if (p.kind[i] == static_cast<uint8_t>(Kind::TopWall)) knownVy_[i] = 0;  // the unknown

  // C u = F + (the linearised change): drags and forces; rotation rows in units of R domega,
  // so that the matrix is symmetric.
  drag_.resize(m);
  forces_.setZero(m);
  Eigen::VectorXd guess(m);  // the last step's non-affine velocities
  for (size_t i = 0; i < n; ++i) {
    const int32_t d = dof_[i];
    if (d < 0) continue;
    drag_[d] = drag_[d + 1] = cd;
    forces_[d] = p.fx[i], forces_[d + 1] = p.fy[i];
    guess[d] = p.vx[i] - knownVx_[i], guess[d + 1] = p.vy[i] - knownVy_[i];
    if (friction) {
      drag_[d + 2] = (4.0 / 3.0) * cd;
      forces_[d + 2] = p.tq[i] / p.R[i];
      guess[d + 2] = p.R[i] * (p.w[i] - wa);
    }
  }
  if (implicitWall) {
    drag_[wallDof_] = s.walls.drag;
    forces_[wallDof_] = rec.walls.topY - in.pressure * s.Lx;
    guess[wallDof_] = lastTopVy;
  }
  collectContacts(s, nl, in);
  stats_ = ImplicitSolveStats{};
  stats_.unknowns = m;
  // Solve, then let the contacts whose state (touching, Coulomb) the solution contradicts switch,
  // and solve again (an active set, each round warm-started), for at most maxRounds solves. A
  // contact the last solve still contradicts moves as that solve assumed, and the next force
  // pass, which takes each contact's state from the geometry, settles it: the rounds after the
  // third switch a contact or two of thousands each and would cost a solve apiece
  // (docs/accuracy.md "The implicit step").
  int64_t iterations = 0;
  const double stepOverContactTime = in.dt * in.law.kn / cd;
  const double tolerance = toleranceOfStep(settings_.tolerance, stepOverContactTime);
  const bool cg = settings_.kind == ImplicitSolverKind::ConjugateGradient;
  for (int round = 0; round < settings_.maxRounds; ++round) {
    // The last solve's residual, moved by the switches.
    const bool residualKnown = round > 0 && cg && tolerance >= kCarriedResidualTolerance;
    applyContactStates(in, residualKnown);
    solveOnce(residualKnown ? nullptr : &guess, tolerance);
    iterations += stats_.iterations;
    ++stats_.solves;
    const StateUpdate update = updateContactStates(in);
    stats_.unsettled = update.contradicted;
    if (update.switched == 0) break;  // the rest switched once already: rounds cannot help
  }
  stats_.iterations = iterations;
  if (implicitWall) {
    s.walls.topVy = u_[wallDof_];
    rec.P_ext = boundary->externalPower(s, rec.walls);
  }

  const double dt = in.dt;
  const double sinceBuild = s.time + dt - nl.time0;
  const double affineShift = flow.gammaDot * sinceBuild;
  double dvisc = 0, dint = 0, maxDisp2 = 0, maxU2 = 0, maxSpin2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const int32_t d = dof_[i];
    double vx = knownVx_[i], vy = knownVy_[i], w = knownW_[i];
    if (d >= 0) {
      const double ux = u_[d], uy = u_[d + 1];
      maxU2 = std::max(maxU2, ux * ux + uy * uy);
      vx += ux, vy += uy;
      dvisc += cd * (vx * ux + vy * uy);
      dint += (p.fx[i] - cd * ux) * vx + (p.fy[i] - cd * uy) * vy;
      if (friction) {
        const double R = p.R[i], spin = u_[d + 2];  // R domega
        maxSpin2 = std::max(maxSpin2, spin * spin);
        w += spin / R;
        dvisc += (4.0 / 3.0) * cd * R * w * spin;
        dint += (p.tq[i] - (4.0 / 3.0) * cd * R * spin) * w;
      }
    } else if (p.kind[i] == static_cast<uint8_t>(Kind::TopWall)) {
      vy = s.walls.topVy;
    }
    maxDisp2 = std::max(maxDisp2, moveDisk(p, i, vx, vy, w, dt, nl, affineShift, flow.origin));
  }
  rec.D_visc = dvisc;
  rec.D_int = dint;
  rec.maxDisp2 = maxDisp2;
  rec.maxSpeed = std::sqrt(maxU2) + std::sqrt(maxSpin2);
  if (boundary) boundary->advance(s, dt);
  s.time += dt;
  ++s.step;
  return rec;
}

}  // namespace shearlab
