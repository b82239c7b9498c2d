// Preparation (the study's protocol): sediment the disks under gravity onto a flat floor in an
// x-periodic box, then freeze a strip of grains at the bottom and one at the top into rough
// walls, with exactly N free disks in between. The "direct" alternative places the disks at a
// chosen packing fraction between two wall strips and relaxes the overlaps.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/physics/rng.h"
#include "engine/physics/state.h"
#include "engine/scene/scene.h"

namespace shearlab {

// A scene that passed field validation but cannot be built (too small, ...).
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double expectedDiskArea(const Scene& s);  // pi/4 <d^2> with the mean diameter D = 1
double largestDiameter(const Scene& s);   // after normalisation
double boxWidth(const Scene& s);
size_t grainsPerWall(const Scene& s, double Lx);
// Throws SceneError naming the fields to change if the box cannot hold rough walls.
void checkBuildable(const Scene& s);

std::vector<double> drawDiameters(const Scene& s, size_t n, Rng& rng);

// Loose non-overlapping lattice of free grains above the floor y = 0, enough for two walls,
// N free disks and a spare strip.
void placeForSedimentation(State& st, const Scene& s, Rng& rng);
// Gravity (force per disk area) that would compress the bottom layer by sediment_overlap.
double sedimentationGravity(const Scene& s, const State& st);
// Freezes the strips of a settled packing: exactly N free disks remain between the walls.
void buildWallsFromSediment(State& st, const Scene& s);
// Bulk packing fraction of the steady flow at (J, mu_p), a rough fit to shearlab's own runs
// (docs/physics.md): phi_c(mu_p) - a(mu_p) J^0.577. Only a starting point; the pre-shear finds the
// real one.
double estimatedFlowPhi(double J, double mu_p);
// Packing fraction the direct preparation places the disks at: initial_phi, or when that is 0
// a little looser than the estimated flow (a loose start compacts under p with forces ~ p; a
// dense one must dilate against the drag, which at high J overloads the contacts).
double directStartPhi(const Scene& s);
// Walls from lattice strips, N free disks at directStartPhi between them (lattice or random).
void placeDirect(State& st, const Scene& s, Rng& rng);
// Mean heights, surfaces and drag of the walls, everything at rest.
void finishWalls(State& st, const Scene& s);

}  // namespace shearlab
