// An immutable picture of the simulation for renderers, the UI and writers: particles in
// stable id order, contacts by id, the box, and the latest sample. Consumers hold a
// shared_ptr<const Snapshot> as long as they like; the engine never touches it again.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/physics/observables.h"

namespace shearlab {

enum class Phase : uint8_t { Sediment = 0, Relax = 1, Shear = 2, Done = 3 };
const char* phaseName(Phase p);

struct SnapshotContact {
  int32_t i, j;   // particle ids; normal from i to j
  double fn, ft;  // normal and tangential force
  double nx, ny;
  bool sliding;
};

struct Snapshot {
  std::string scene;
  Phase phase = Phase::Sediment;
  int64_t step = 0;
  double time = 0, strain = 0, gammaDot = 0, mu_p = 0;
  double Lx = 0, yBottom = 0, yTop = 0, topShift = 0;
  double bulkLo = 0, bulkHi = 0;  // bulk slab used for statistics
  // Lees-Edwards box [0, Lx) x [yBottom, yTop): its copies one box up are shifted by
  // topShift along x (render/periodic_images.h draws them); no wall grains.
  bool leesEdwards = false;
  std::vector<double> x, y, R, vx, vy, w, theta;  // x wrapped into [0, Lx)
  std::vector<uint8_t> kind;
  std::vector<SnapshotContact> contacts;
  std::optional<Sample> latest;
  uint64_t checksum = 0;  // snapshotChecksum() when published: a reader can tell it is whole
  size_t size() const { return x.size(); }
};

// FNV-1a over the step, the box and every per-disk and per-contact array.
uint64_t snapshotChecksum(const Snapshot& s);

}  // namespace shearlab
