// Rigid clusters by the pebble game (issue 9). Frictional packings: the 2D frictional pebble
// game of Henkes, Quint, Fily & Schwarz (PRL 116, 028301, 2016), i.e. the (3,3) body-bar game
// (Jacobs & Thorpe; Hendrickson; Lee & Streinu): a disk is a body with 3 degrees of freedom, a
// rolling contact 2 bars, a sliding contact 1, each wall strip one rigid body. At mu_p = 0
// rotations carry no constraint: the (2,3) bar-joint game on positions, a wall strip made
// rigid by a triangulated chain of bars between its touched grains.
//
// Rigid clusters: after all bars are played, every rigid component (maximal tight set) is
// found by the pebble-pinning test: l = 3 pebbles are pinned on a seed that is itself tight (a
// body in the (3,3) game, the ends of an edge in the (2,3) game) and each neighbour w of the
// growing cluster is asked for one more free pebble; w is rigid with the seed exactly when that
// search fails, and then the whole failed search region (closed, holding only the pinned
// pebbles, hence tight) joins the cluster. Components are connected, so growing over
// neighbours finds all of them. (3,3) components partition the bodies; (2,3) ones share at most
// a vertex (a pin) and partition the edges.
//
// The contact network is taken as a finite framework: contacts across the periodic x boundary
// are bars like any other (as in Henkes et al.), and rigidity is generic (counting) rigidity.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"
#include "engine/run/snapshot.h"

namespace shearlab {

// A multigraph of bodies: the pebble game's input.
struct RigidityGraph {
  int pebbles = 3;  // per body: 3 (frictional, rotations count) or 2 (frictionless)
  int32_t bodies = 0;
  struct Edge {
    int32_t a, b;
    int32_t bars;  // 1 or 2 (a pair of bars between the same bodies)
  };
  std::vector<Edge> edges;
};

struct PebbleGameResult {
  std::vector<int32_t> independentBars;    // per edge: bars the game accepted
  int64_t independent = 0, redundant = 0;  // bars
  // dof - independent - trivial motions, trivial = min(3, pebbles * |C|) per connected
  // component C of the graph (isolated bodies included).
  int64_t floppyModes = 0;
  // Rigid components with >= 2 bodies (bodies in ascending order); a body in none is floppy
  // with respect to all its neighbours.
  std::vector<std::vector<int32_t>> clusters;
  std::vector<int32_t> edgeCluster;  // per edge: its component, -1 when in none
};

PebbleGameResult playPebbleGame(const RigidityGraph& g);

// Contacts of a packing, by particle index of the caller's choice.
struct RigidityContact {
  int32_t i, j;
  bool sliding;
};
struct RigidityInput {
  std::vector<uint8_t> kind;  // Kind per particle
  std::vector<RigidityContact> contacts;
  bool friction = true;  // false: the (2,3) game
};

// From a snapshot (particle ids; contacts in Snapshot::contacts order) or from the engine's
// state (current particle order; pairs with fn > 0).
RigidityInput rigidityInput(const Snapshot& s);
RigidityInput rigidityInput(const State& s, const NeighborList& nl, bool friction);

struct RigidClusterInfo {
  int32_t disks = 0;                 // free disks
  bool bottom = false, top = false;  // contains (a grain of) that wall
};

struct RigidityResult {
  bool friction = true;
  // Per particle: rigid cluster id (0 = most free disks), -1 when floppy or excluded. A free
  // disk in several (2,3) components (a pin) carries the largest; wall grains their wall's.
  std::vector<int32_t> cluster;
  std::vector<uint8_t> excluded;   // per particle: free disk left out (< 2 contacts, iterated)
  std::vector<uint8_t> redundant;  // per contact: at least one of its bars is redundant
  std::vector<RigidClusterInfo> clusters;  // by id, most free disks first
  int64_t bodies = 0, independent = 0, redundantBars = 0, floppyModes = 0;
  int64_t freeDisks = 0, includedDisks = 0;

  int64_t clustersWithAtLeast(int32_t disks) const;
  double largestShare() const;  // largest cluster's free disks / all free disks
  bool spanning() const;        // some cluster contains both walls
};

RigidityResult analyseRigidity(const RigidityInput& in);

// How the clusters of at least `minDisks` free disks turn: each cluster's rigid-body rotation
// rate (least squares over its free disks' velocities about their centre, x by the minimum
// image), relative to the affine flow's -gamma_dot / 2, in units of gamma_dot, averaged with
// the clusters' sizes as weights. NaN when there is no such cluster (or gamma_dot is 0).
// 0: the blocks turn with the flow's vorticity; 0.5: they do not turn at all.
struct Kinematics {
  const std::vector<double>&x, &y, &vx, &vy;  // per particle, the order of RigidityResult
  const std::vector<uint8_t>& kind;
  double Lx;
};
double rigidRotation(const RigidityResult& r, const Kinematics& k, double gammaDot,
                     int32_t minDisks = 10);

// Clusters of >= 3 free disks counted in bins of size [3, 4), [4, 8), [8, 16), ... up to the
// largest: `lower` gets each bin's lowest size.
std::vector<int64_t> clusterSizeHistogram(const RigidityResult& r, std::vector<int64_t>& lower);

}  // namespace shearlab
