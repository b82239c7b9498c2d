// DIR/trajectory.xyz: frames of extended XYZ (xyz.h) appended every `every` of shear strain,
// each with its Time, Strain and Step in the comment line, for OVITO and ASE to scrub through;
// with contacts, each frame's contacts go to DIR/trajectory.contacts as one block (xyz.h,
// contactsBlock) with the same Step. A frame goes to each file in one write and is cut back
// off both if a write fails; a resumed run first cuts the files back to the frames its
// checkpoint had seen, so they never hold a torn or a duplicate frame, and hold the same steps.
#pragma once
#include <cstdint>
#include <string>

#include "engine/run/snapshot.h"

namespace shearlab {

class TrajectoryWriter {
 public:
  // Starts a new file (truncating); `contacts`: and contactsPathFor(path) beside it.
  static TrajectoryWriter create(const std::string& path, bool contacts = false);
  // Reopens `path` keeping its complete frames with Step <= `lastStep` (the checkpoint's step)
  // and cutting off what follows: frames written after the checkpoint and a torn last frame.
  // With `contacts` the contacts file is cut back by the same rule, and then both to the
  // frames they have in common (the same steps in the same order), so frame k of one is
  // block k of the other. A missing file is created empty.
  static TrajectoryWriter resume(const std::string& path, int64_t lastStep, bool contacts = false);
  TrajectoryWriter(TrajectoryWriter&& o) noexcept;
  TrajectoryWriter& operator=(TrajectoryWriter&&) = delete;
  ~TrajectoryWriter();

  void append(const Snapshot& snap);
  int64_t frames() const { return frames_; }
  int64_t bytes() const { return bytes_; }
  bool contacts() const { return contactsFd_ >= 0; }
  const std::string& contactsPath() const { return contactsPath_; }

 private:
  TrajectoryWriter() = default;
  std::string path_, contactsPath_;
  int fd_ = -1, contactsFd_ = -1;
  int64_t bytes_ = 0, contactsBytes_ = 0, frames_ = 0;
};

// When frames are due: at shear steps 0, k, 2k, ... with k the steps in `everyStrain`.
class TrajectorySchedule {
 public:
  // `strainPerStep` = gamma_dot dt; `step` and `shearing` describe the state the run starts
  // from (a resumed run's frame at its checkpoint's step is already in the file).
  TrajectorySchedule(double everyStrain, double strainPerStep, int64_t step, bool shearing);
  bool due(int64_t step, bool shearing) const { return shearing && step >= next_; }
  void advance() { next_ += every_; }
  int64_t everySteps() const { return every_; }

 private:
  int64_t every_, next_;
};

}  // namespace shearlab
