// Checkpoint files: a header (format, engine version, scene hash and JSON, log length) and the
// simulation's full state, closed by an FNV-1a checksum over everything before it. Written to
// a temporary file, flushed to disk and renamed, so a checkpoint is either whole or absent.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/binary_io.h"

namespace shearlab {

class Simulation;

struct CheckpointHeader {
  std::string version;
  std::string sceneHash;
  std::string sceneJson;
  int64_t logBytes = 0;    // length of observables.jsonl that this state has written
  double wallSeconds = 0;  // run time so far, for the cost report
};

void writeCheckpoint(const std::string& path, const CheckpointHeader& header,
                     const Simulation& sim);

struct CheckpointFile {
  CheckpointHeader header;
  std::vector<char> payload;  // Simulation::save data, checksum verified
};
// Throws CheckpointError saying what is wrong (missing, not a checkpoint, truncated, corrupt).
CheckpointFile readCheckpoint(const std::string& path);

// Writes `bytes` to `path` atomically (temporary file, fsync, rename). Throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace shearlab
