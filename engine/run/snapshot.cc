#include "engine/run/snapshot.h"

#include "engine/io/binary_io.h"

namespace shearlab {
namespace {

template <class T>
uint64_t hashArray(const std::vector<T>& v, uint64_t h) {
  return v.empty() ? h : fnv1a64(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T), h);
}

template <class T>
uint64_t hashValue(const T& v, uint64_t h) {
  return fnv1a64(reinterpret_cast<const char*>(&v), sizeof(T), h);
}

}  // namespace

uint64_t snapshotChecksum(const Snapshot& s) {
  uint64_t h = hashValue(s.step, fnv1a64(nullptr, 0));
  for (double v : {s.strain, s.Lx, s.yBottom, s.yTop, s.topShift}) h = hashValue(v, h);
  for (const auto* a : {&s.x, &s.y, &s.R, &s.vx, &s.vy, &s.w, &s.theta}) h = hashArray(*a, h);
  h = hashArray(s.kind, h);
  for (const SnapshotContact& c : s.contacts) {
    for (int32_t v : {c.i, c.j}) h = hashValue(v, h);
    for (double v : {c.fn, c.ft, c.nx, c.ny}) h = hashValue(v, h);
    h = hashValue(c.sliding, h);
  }
  return h;
}

}  // namespace shearlab
