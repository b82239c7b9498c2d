// The implicit overdamped step (integrator "overdamped_implicit", docs/physics.md "Implicit
// overdamped step"): the force balance of the explicit step, taken with the contact forces
// linearised about the start of the step (one Newton step of backward Euler):
//   C u = F(x) - dt K (V^known + u),   V = V^known + u,
// with C the drags (c_d per translation, (4/3) c_d R^2 per rotation, eta_w for the top wall's
// height), K the stiffness of the contacts in touch at the end of the step (k_n along n; k_t
// along t for sticking contacts; none for sliding ones, whose force sits at the Coulomb cap),
// found by an active set, and V^known the affine flow for free disks and the imposed velocities
// of wall grains. The top wall's height is solved with the disks, in the pre-shear too
// (Simulation leaves the affine barostat off for implicit scenes: an explicit update of the
// whole packing, unstable at large steps). C + dt K is symmetric positive definite: the step is
// stable at any dt, and
// conjugate gradient (Jacobi-preconditioned, started from the last step's velocities) or a
// sparse Cholesky factorisation solves it. The conjugate gradient is matrix-free: it applies
// K through the contacts' rows, which costs less than assembling it.
//
// Energy: contacts keep their lagged power (start-of-step forces, docs/physics.md), so the
// per-step identity gains the scheme's own term
//   P_ext = D_visc + D_cont + D_int,   D_int = sum_free (F - C u) . V   (= dt V.K.V + wall terms),
// which vanishes like dt. Shear only: preparation runs the explicit step.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/physics/integrators.h"

namespace shearlab {

enum class ImplicitSolverKind { ConjugateGradient, Cholesky };

struct ImplicitSolverSettings {
  ImplicitSolverKind kind = ImplicitSolverKind::ConjugateGradient;
  double tolerance = 1e-3;  // CG: relative residual |b - A u| / |b|
  int maxRounds = 3;        // solves that settle the contact states
};

struct ImplicitSolveStats {
  int64_t unknowns = 0;
  int64_t solves = 0;      // linear solves of the step (one more per round of contact switches)
  int64_t iterations = 0;  // CG iterations (0 for Cholesky)
  double residual = 0;     // relative residual reached
  int64_t unsettled = 0;   // contacts whose state the final solve contradicts (switched or not)
};

// The solves' tolerance at a step of that many contact times. The step's own error grows like
// the step (backward Euler is first order), so a solve need be no more accurate than a share of
// it: the tolerance grows like the step from one contact time, by at most kImplicitToleranceGrowth
// and to at most kImplicitLoosestTolerance (the loosest measured to keep the J = 1e-4 steady state
// over six seeds; docs/accuracy.md "The tolerance follows the step", "Fewer instructions per
// iteration"). At a contact time or less it is the scene's.
inline constexpr double kImplicitToleranceGrowth = 20;
inline constexpr double kImplicitLoosestTolerance = 2e-2;
double toleranceOfStep(double tolerance, double stepOverContactTime);

class OverdampedImplicit final : public Integrator {
 public:
  void setSolver(const ImplicitSolverSettings& s) { settings_ = s; }
  StepRecord step(State& s, NeighborList& nl, Boundary* boundary, const StepInputs& in) override;
  const ImplicitSolveStats& lastSolve() const { return stats_; }

  // Coulomb state of a contact over the step: its tangential spring holds (Stick), or its
  // force sits at the cap mu f_N against a slip of sign +1 or -1 along t (Slide).
  enum class Coulomb : int8_t { Stick, SlidePositive, SlideNegative };
  struct Contact {
    double knDt, ktDt;          // 0 unless the contact touches at the end (and, for ktDt, sticks)
    double gn, gt;              // relative velocity of the known motions alone
    double fnLinear;            // k_n (R_i + R_j - r) at the start: < 0 for a gap
    double fn, ft, xi;          // the force pass's forces (0 for a gap) and tangential spring
    double fnEnd;               // f_N at the end of the step, from the last solve
    double solvedUn, solvedUt;  // B u of the last solve (its unknowns' share of the velocity)
    double dfn, dft;            // the force change that its state fixes (its share of b)
    bool touching;              // in touch at the end of the step
    bool fresh;                 // a gap at the start: no tangential force over this step
    Coulomb coulomb;
    bool switchedNormal, switchedCoulomb;  // this step's solves changed that state already
    int32_t freePair, wallPair;            // its entry in freePairs_ or wallPairs_ (the other -1)
  };
  // A contact's two rows of B (relative normal and tangential velocity of the contact point in
  // the unknowns; K dt = B^T diag(kn dt, kt dt) B) follow from its normal alone, so they are
  // applied, not stored. Between two free disks, most of them (x, y, R domega of each disk):
  struct FreePair {
    int32_t i, j;  // the disks' first unknowns
    double nx, ny;
    double knDt, ktDt;  // set in touchingFreePairs_ only; freePairs_ holds the geometry
  };
  // Between a free disk and a wall grain: the disk's rows, and the top wall's height when it
  // is solved.
  struct WallPair {
    int32_t disk;  // the disk's first unknown
    int32_t wall;  // the top wall's v_y unknown, or -1 (a bottom grain, or the wall held)
    double side;   // +1 if the disk is the pair's j, -1 if its i
    double nx, ny;
    double knDt, ktDt;  // as FreePair's
  };

 private:
  void collectContacts(const State& s, const NeighborList& nl, const StepInputs& in);
  // b = the forces, the known motions' share, and each contact's force change that its state
  // fixes (a sliding one's to the cap, a separating one's to zero); K (and its diagonal) from
  // the touching ones. After a solve, updateResidual moves b and its residual r by the
  // contacts that changed alone, which saves the next solve an application of the operator.
  void applyContactStates(const StepInputs& in, bool updateResidual);
  // Contacts whose state the solution contradicts switch, unless they switched once already.
  struct StateUpdate {
    int switched = 0, contradicted = 0;
  };
  StateUpdate updateContactStates(const StepInputs& in);
  // From guess, or with none from u_ and its residual r_.
  void solveOnce(const Eigen::VectorXd* guess, double tolerance);
  void applyOperator(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;  // y = (C + dt K) x
  template <bool Rotation>
  void applyPairs(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;  // y += dt K x
  void solveConjugateGradient(const Eigen::VectorXd* guess, double tolerance);
  void solveCholesky();

  ImplicitSolverSettings settings_;
  ImplicitSolveStats stats_;
  // Per particle: its first unknown (x, y and, with friction, R domega), or -1 if it has none.
  std::vector<int32_t> dof_;
  int32_t wallDof_ = -1;                            // the top wall's v_y; -1 when explicit
  std::vector<double> knownVx_, knownVy_, knownW_;  // V^known per particle
  std::vector<Contact> contacts_;
  std::vector<FreePair> freePairs_;
  std::vector<WallPair> wallPairs_;
  std::vector<FreePair> touchingFreePairs_;  // those in touch at the end: what K holds
  std::vector<WallPair> touchingWallPairs_;
  bool friction_ = false;               // unknowns per disk: 3 with friction, else 2
  Eigen::VectorXd drag_;                // C, the diagonal
  Eigen::VectorXd diag_;                // C + dt K's diagonal: the preconditioner
  Eigen::VectorXd forces_, b_, u_, r_;  // forces_: F(x) per unknown; r_ = b_ - A u_
};

}  // namespace shearlab
