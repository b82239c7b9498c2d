#include "trajectory.h"

#include "append_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "xyz.h"

namespace shearlab {
namespace {

// Step=N from a comment line; -1 when absent or not a number.
int64_t stepOf(const std::string& comment) {
  size_t at = 0;
  while ((at = comment.find("Step=", at)) != std::string::npos) {
    if (at == 0 || comment[at - 1] == ' ' || comment[at - 1] == '\t') {
      try {
        return std::stoll(comment.substr(at + 5));
      } catch (...) {
        return -1;
      }
    }
    at += 5;
  }
  return -1;
}

// Bytes of the leading complete frames whose step is at most `lastStep`, and their number.
std::pair<int64_t, int64_t> keptPrefix(const std::string& path, int64_t lastStep) {
  std::ifstream f(path, std::ios::binary);
  int64_t offset = 0, kept = 0, frames = 0;
  std::string line;
  // One line with its newline; false at the end or on a line the file cuts short.
  auto next = [&]() {
    if (!std::getline(f, line) || f.eof()) return false;
    offset += static_cast<int64_t>(line.size()) + 1;
    return true;
  };
  while (next()) {
    long long n = -1;
    try {
      n = std::stoll(line);
    } catch (...) {
      break;
    }
    if (n < 0 || !next()) break;
    const int64_t step = stepOf(line);
    if (step < 0 || step > lastStep) break;
    long long k = 0;
    while (k < n && next()) ++k;
    if (k < n) break;
    kept = offset;
    ++frames;
  }
  return {kept, frames};
}

}  // namespace

TrajectoryWriter TrajectoryWriter::create(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + path + "': " + std::strerror(errno));
  return TrajectoryWriter(path, fd, 0, 0);
}

TrajectoryWriter TrajectoryWriter::resume(const std::string& path, int64_t lastStep) {
  const auto [bytes, frames] = keptPrefix(path, lastStep);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot reopen '" + path + "': " + std::strerror(errno));
  if (::ftruncate(fd, bytes) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error("cannot truncate '" + path + "': " + std::strerror(error));
  }
  return TrajectoryWriter(path, fd, bytes, frames);
}

TrajectoryWriter::TrajectoryWriter(TrajectoryWriter&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), bytes_(o.bytes_), frames_(o.frames_) {
  o.fd_ = -1;
}

TrajectoryWriter::~TrajectoryWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void TrajectoryWriter::append(const Snapshot& snap) {
  const std::string out = extendedXyzFrame(snap);
  appendWholeRecord(fd_, bytes_, out, path_);
  bytes_ += static_cast<int64_t>(out.size());
  ++frames_;
}

TrajectorySchedule::TrajectorySchedule(double everyStrain, double strainPerStep, int64_t step,
                                       bool shearing)
    : every_(std::max<int64_t>(1, std::llround(everyStrain / strainPerStep))),
      next_(shearing ? (step / every_ + 1) * every_ : 0) {}

}  // namespace shearlab
