#include "engine/io/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "engine/physics/simulation.h"

namespace shearlab {
namespace {
const char kMagic[] = "SHEARLAB-CHECKPOINT";
constexpr uint32_t kFileFormat = 1;

std::string systemError(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

void writeAll(int fd, const char* data, size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(systemError("cannot write", path));
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
}
}  // namespace

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(systemError("cannot create", tmp));
  try {
    writeAll(fd, bytes.data(), bytes.size(), tmp);
    if (::fsync(fd) != 0) throw std::runtime_error(systemError("cannot flush", tmp));
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(systemError("cannot close", tmp));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(systemError("cannot rename into", path));
  }
  // Make the rename itself durable (best effort: the file is already whole either way).
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void writeCheckpoint(const std::string& path, const CheckpointHeader& h, const Simulation& sim) {
  BinaryWriter w;
  w.put(std::string(kMagic));
  w.put(kFileFormat);
  w.put(h.version);
  w.put(h.sceneHash);
  w.put(h.sceneJson);
  w.put(h.logBytes);
  w.put(h.wallSeconds);
  BinaryWriter state;
  sim.save(state);
  w.put(state.bytes());
  const uint64_t sum = fnv1a64(w.bytes().data(), w.bytes().size());
  w.put(sum);
  writeFileAtomically(path, std::string(w.bytes().begin(), w.bytes().end()));
}

CheckpointFile readCheckpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError("cannot open checkpoint '" + path + "'");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)),
                                std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(uint64_t))
    throw CheckpointError("checkpoint '" + path + "' is empty or truncated");
  const size_t body = bytes.size() - sizeof(uint64_t);
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  BinaryReader r(bytes.data(), body);
  CheckpointFile out;
  try {
    std::string magic;
    r.get(magic);
    if (magic != kMagic) throw CheckpointError("'" + path + "' is not a shearlab checkpoint");
  } catch (const CheckpointError&) {
    throw CheckpointError("'" + path + "' is not a shearlab checkpoint");
  }
  if (fnv1a64(bytes.data(), body) != stored)
    throw CheckpointError("checkpoint '" + path + "' is corrupt or truncated (checksum mismatch)");
  if (r.read<uint32_t>() != kFileFormat)
    throw CheckpointError("checkpoint '" + path + "' has an unknown file format");
  r.get(out.header.version);
  r.get(out.header.sceneHash);
  r.get(out.header.sceneJson);
  r.get(out.header.logBytes);
  r.get(out.header.wallSeconds);
  r.get(out.payload);
  if (!r.atEnd()) throw CheckpointError("checkpoint '" + path + "' has trailing data");
  return out;
}

}  // namespace shearlab
