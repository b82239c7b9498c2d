// The stiffest mode of the overdamped step's linearisation: lambda_max of D^-1 K, with D the
// drags of the degrees of freedom (x, y and rotation of each free disk, the top wall's height)
// and K the stiffness of the contacts in touch (k_n along n; k_t along t for sticking
// contacts, none for sliding ones). Power iteration on the symmetric D^-1/2 K D^-1/2; its
// Rayleigh quotient approaches lambda_max from below. Shared by the guards' stability check
// (a cold start, many iterations) and the adaptive step (a warm start, a few per step).
#pragma once
#include <vector>

#include "engine/physics/contacts.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"

namespace shearlab {

struct ModeWeights {
  // 1/sqrt(drag) per grain, for translation and rotation (0: the grain does not move that way)
  std::vector<double> translation, rotation;
  double wall = 0;  // 1/sqrt(drag) of the top wall's height; 0: held
};

struct StiffestMode {
  double lambda = 0;     // Rayleigh quotient after the last iteration (<= lambda_max)
  double wallShare = 0;  // weight of the top wall's height in the mode (0..1)
  // The largest diagonal entry (also <= lambda_max): where a warm start has not yet found a
  // mode that just appeared (a new contact on a small disk), this one already sees it.
  double diagonal = 0;
  bool friction = false;  // the mode's stiffness had tangential springs (else a cold start)
  // The mode by grain id (3 per grain: x, y, rotation, then the wall), to warm-start the next
  // estimate: grains are reordered at neighbour rebuilds, their ids are not.
  std::vector<double> vector;
  // Reused between calls (not state): the adaptive step estimates once per step, and fresh
  // buffers of 3 N doubles each time were allocations, above 128 kB fresh pages from the kernel.
  std::vector<double> work, gradient, diagonals;
};

// The inertial step's normal dashpots (between free disks; inertial_integrator.cc) act with
// the last velocities: in its linearisation each adds 2 c_n / dt to its contact's normal
// stiffness, so that dt lambda_max < 2 stays the bound (dt^2 K + 2 c_n dt < 4 m + 2 c_d dt).
struct NormalDashpots {
  double zeta = 0;     // damping ratio; 0: none
  double density = 0;  // the disks' mass per area
  double dt = 1;
};

// `mode.vector` is the start, refined by `warmIterations`; a fixed random start, refined by
// `coldIterations`, replaces it when its size or friction does not fit (tangential springs
// appearing at the shear's start) or it is zero (a state without contacts). On return it
// holds the last iterate. The estimate is reproducible: it depends on the state and start only.
void iterateStiffestMode(const State& s, const NeighborList& nl, const ContactLaw& law,
                         const ModeWeights& weights, int warmIterations, int coldIterations,
                         StiffestMode& mode, const NormalDashpots& dashpots = {});

// The weights of the drags: c_d per translation, (4/3) c_d R^2 per rotation when disks
// rotate, wallDrag for the top wall (0: held). With disks of density rho > 0 (the inertial
// step, implicit drag, stable below dt^2 K < 4 m + 2 c_d dt) each drag gains 2 m / dt
// (2 I / dt for rotation); rho = 0 is the overdamped step.
ModeWeights dragWeights(const State& s, bool rotation, double wallDrag, double rho = 0,
                        double dt = 1);
// The same into `w`, reusing its memory.
void fillDragWeights(const State& s, bool rotation, double wallDrag, double rho, double dt,
                     ModeWeights& w);

}  // namespace shearlab
