// Little binary (de)serialiser for checkpoints: plain values and vectors of plain values.
// The reader checks every length against what is left, so a truncated or corrupt file gives
// a CheckpointError instead of a crash.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace shearlab {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class BinaryWriter {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* b = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
  }
  template <typename T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<uint64_t>(v.size());
    if (v.empty()) return;  // data() may be null
    const auto* b = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), b, b + v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put<uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class BinaryReader {
 public:
  BinaryReader(const char* data, size_t size) : p_(data), end_(data + size) {}
  template <typename T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
  }
  template <typename T>
  void get(std::vector<T>& v) {
    uint64_t n = 0;
    get(n);
    if (n > static_cast<uint64_t>(end_ - p_) / sizeof(T)) fail();
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), p_, n * sizeof(T));  // data() may be null when empty
    p_ += n * sizeof(T);
  }
  void get(std::string& s) {
    uint64_t n = 0;
    get(n);
    need(n);
    s.assign(p_, n);
    p_ += n;
  }
  template <typename T>
  T read() {
    T v{};
    get(v);
    return v;
  }
  bool atEnd() const { return p_ == end_; }

 private:
  void need(uint64_t n) const {
    if (n > static_cast<uint64_t>(end_ - p_)) fail();
  }
  [[noreturn]] static void fail() { throw CheckpointError("checkpoint data is truncated"); }
  const char* p_;
  const char* end_;
};

// FNV-1a 64-bit: the checksum of checkpoints and the scene hash.
inline uint64_t fnv1a64(const char* data, size_t n, uint64_t h = 0xcbf29ce484222325ULL) {
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace shearlab
