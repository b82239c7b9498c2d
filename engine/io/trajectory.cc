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
#include <vector>

#include "xyz.h"

namespace shearlab {
namespace {

// KEY=N (an integer) from a comment line; -1 when absent or not a number.
int64_t integerOf(const std::string& comment, const std::string& key) {
  const std::string tag = key + "=";
  size_t at = 0;
  while ((at = comment.find(tag, at)) != std::string::npos) {
    if (at == 0 || comment[at - 1] == ' ' || comment[at - 1] == '\t') {
      try {
        return std::stoll(comment.substr(at + tag.size()));
      } catch (...) {
        return -1;
      }
    }
    at += tag.size();
  }
  return -1;
}

// A complete record of the file: its step and the byte just after it.
struct Kept {
  int64_t step, end;
};

// Reads `path` line by line; `next` gives one line without its newline and is false at the
// end or on a last line the file cuts short.
class Lines {
 public:
  explicit Lines(const std::string& path) : f_(path, std::ios::binary) {}
  bool next(std::string& line) {
    if (!std::getline(f_, line) || f_.eof()) return false;
    offset_ += static_cast<int64_t>(line.size()) + 1;
    return true;
  }
  int64_t offset() const { return offset_; }

 private:
  std::ifstream f_;
  int64_t offset_ = 0;
};

// The leading complete XYZ frames whose step is at most `lastStep`.
std::vector<Kept> keptFrames(const std::string& path, int64_t lastStep) {
  Lines in(path);
  std::vector<Kept> kept;
  std::string line;
  while (in.next(line)) {
    long long n = -1;
    try {
      n = std::stoll(line);
    } catch (...) {
      break;
    }
    if (n < 0 || !in.next(line)) break;
    const int64_t step = integerOf(line, "Step");
    if (step < 0 || step > lastStep) break;
    long long k = 0;
    while (k < n && in.next(line)) ++k;
    if (k < n) break;
    kept.push_back({step, in.offset()});
  }
  return kept;
}

// The leading complete contact blocks (xyz.h, contactsBlock) whose step is at most `lastStep`.
std::vector<Kept> keptBlocks(const std::string& path, int64_t lastStep) {
  Lines in(path);
  std::vector<Kept> kept;
  std::string line;
  while (in.next(line)) {
    if (line.empty() || line[0] != '#') break;
    const int64_t step = integerOf(line, "Step"), n = integerOf(line, "Contacts");
    if (step < 0 || step > lastStep || n < 0) break;
    int64_t k = 0;
    while (k < n && in.next(line)) ++k;
    if (k < n) break;
    kept.push_back({step, in.offset()});
  }
  return kept;
}

int openForAppend(const std::string& path, bool truncate) {
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | (truncate ? O_TRUNC : 0), 0644);
  if (fd < 0)
    throw std::runtime_error(std::string(truncate ? "cannot create '" : "cannot reopen '") + path +
                             "': " + std::strerror(errno));
  return fd;
}

void truncateTo(int fd, int64_t bytes, const std::string& path) {
  if (::ftruncate(fd, bytes) != 0)
    throw std::runtime_error("cannot truncate '" + path + "': " + std::strerror(errno));
}

}  // namespace

TrajectoryWriter TrajectoryWriter::create(const std::string& path, bool contacts) {
  TrajectoryWriter w;
  w.path_ = path;
  w.fd_ = openForAppend(path, true);
  if (contacts) {
    w.contactsPath_ = contactsPathFor(path);
    w.contactsFd_ = openForAppend(w.contactsPath_, true);
  }
  return w;
}

TrajectoryWriter TrajectoryWriter::resume(const std::string& path, int64_t lastStep,
                                          bool contacts) {
  std::vector<Kept> frames = keptFrames(path, lastStep);
  TrajectoryWriter w;  // closes what it opened if a truncation throws
  w.path_ = path;
  if (contacts) {
    w.contactsPath_ = contactsPathFor(path);
    std::vector<Kept> blocks = keptBlocks(w.contactsPath_, lastStep);
    size_t common = 0;
    while (common < frames.size() && common < blocks.size() &&
           frames[common].step == blocks[common].step)
      ++common;
    frames.resize(common);
    blocks.resize(common);
    w.contactsBytes_ = blocks.empty() ? 0 : blocks.back().end;
    w.contactsFd_ = openForAppend(w.contactsPath_, false);
    truncateTo(w.contactsFd_, w.contactsBytes_, w.contactsPath_);
  }
  w.bytes_ = frames.empty() ? 0 : frames.back().end;
  w.frames_ = static_cast<int64_t>(frames.size());
  w.fd_ = openForAppend(path, false);
  truncateTo(w.fd_, w.bytes_, path);
  return w;
}

TrajectoryWriter::TrajectoryWriter(TrajectoryWriter&& o) noexcept
    : path_(std::move(o.path_)),
      contactsPath_(std::move(o.contactsPath_)),
      fd_(o.fd_),
      contactsFd_(o.contactsFd_),
      bytes_(o.bytes_),
      contactsBytes_(o.contactsBytes_),
      frames_(o.frames_) {
  o.fd_ = o.contactsFd_ = -1;
}

TrajectoryWriter::~TrajectoryWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (contactsFd_ >= 0) ::close(contactsFd_);
}

void TrajectoryWriter::append(const Snapshot& snap) {
  const std::string out = extendedXyzFrame(snap);
  appendWholeRecord(fd_, bytes_, out, path_);
  if (contactsFd_ >= 0) {
    const std::string block = contactsBlock(snap);
    try {
      appendWholeRecord(contactsFd_, contactsBytes_, block, contactsPath_);
    } catch (...) {
      // The frame goes too: both files keep the same frames.
      if (::ftruncate(fd_, bytes_) != 0) {
        // the contacts' error is the one to report
      }
      throw;
    }
    contactsBytes_ += static_cast<int64_t>(block.size());
  }
  bytes_ += static_cast<int64_t>(out.size());
  ++frames_;
}

TrajectorySchedule::TrajectorySchedule(double everyStrain, double strainPerStep, int64_t step,
                                       bool shearing)
    : every_(std::max<int64_t>(1, std::llround(everyStrain / strainPerStep))),
      next_(shearing ? (step / every_ + 1) * every_ : 0) {}

}  // namespace shearlab
