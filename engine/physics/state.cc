#include "engine/physics/state.h"

#include <algorithm>

#include "engine/physics/array_slack.h"

namespace shearlab {
namespace {
template <typename T>
void permuteArray(std::vector<T>& a, const std::vector<int32_t>& order, std::vector<T>& scratch) {
  reserveWithSlack(scratch, order.size());
  scratch.resize(order.size());
  for (size_t k = 0; k < order.size(); ++k) scratch[k] = a[order[k]];
  a.swap(scratch);
}
}  // namespace

void Particles::resize(size_t n) {
  // No slack here: preparation adds disks one at a time, and an exact reserve on each would
  // copy every array every time. Each neighbour rebuild's permute gives the slack.
  for (auto* a : {&x, &y, &R, &vx, &vy, &w, &theta, &fx, &fy, &tq}) a->resize(n, 0.0);
  kind.resize(n, 0);
  id.resize(n, 0);
}

void Particles::permute(const std::vector<int32_t>& order) {
  std::vector<double> scratch;
  for (auto* a : {&x, &y, &R, &vx, &vy, &w, &theta, &fx, &fy, &tq})
    permuteArray(*a, order, scratch);
  std::vector<uint8_t> s8;
  permuteArray(kind, order, s8);
  std::vector<int32_t> s32;
  permuteArray(id, order, s32);
}

size_t Particles::countKind(Kind k) const {
  return static_cast<size_t>(std::count(kind.begin(), kind.end(), static_cast<uint8_t>(k)));
}

std::optional<std::pair<double, double>> Particles::heightRange(Kind k) const {
  std::optional<std::pair<double, double>> range;
  for (size_t i = 0; i < size(); ++i) {
    if (kind[i] != static_cast<uint8_t>(k)) continue;
    if (!range)
      range.emplace(y[i], y[i]);
    else
      range->first = std::min(range->first, y[i]), range->second = std::max(range->second, y[i]);
  }
  return range;
}

}  // namespace shearlab
