// DIR/trajectory.xyz: frames of extended XYZ (xyz.h) appended every `every` of shear strain,
// each with its Time, Strain and Step in the comment line, for OVITO and ASE to scrub through.
// A frame goes to the file in one write and is cut back off if that write fails; a resumed run
// first cuts the file back to the frames its checkpoint had seen, so the file never holds a
// torn or a duplicate frame.
#pragma once
#include <cstdint>
#include <string>

#include "../snapshot.h"

namespace shearlab {

class TrajectoryWriter {
 public:
  // Starts a new file (truncating).
  static TrajectoryWriter create(const std::string& path);
  // Reopens `path` keeping its complete frames with Step <= `lastStep` (the checkpoint's step)
  // and cutting off what follows: frames written after the checkpoint and a torn last frame.
  // A missing file is created empty.
  static TrajectoryWriter resume(const std::string& path, int64_t lastStep);
  TrajectoryWriter(TrajectoryWriter&& o) noexcept;
  TrajectoryWriter& operator=(TrajectoryWriter&&) = delete;
  ~TrajectoryWriter();

  void append(const Snapshot& snap);
  int64_t frames() const { return frames_; }
  int64_t bytes() const { return bytes_; }

 private:
  TrajectoryWriter(std::string path, int fd, int64_t bytes, int64_t frames)
      : path_(std::move(path)), fd_(fd), bytes_(bytes), frames_(frames) {}
  std::string path_;
  int fd_ = -1;
  int64_t bytes_ = 0, frames_ = 0;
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
