#include "engine/scene/scene.h"

#include <algorithm>
#include <sstream>

namespace shearlab {

double Scene::dt() const {
  const double gd = gammaDot();
  return gd > 0 ? std::min(contactDt(), max_affine_step * Delta / gd) : contactDt();
}

int64_t Scene::stepsPerStrain() const {
  return std::max<int64_t>(1, std::llround(1.0 / (gammaDot() * dt())));
}
int64_t Scene::shearSteps() const {
  // A whole number of sampling intervals: the run ends on the sample nearest to `strain`.
  const int64_t samples = std::max<int64_t>(1, std::llround(strain / sample_every));
  return samples * stepsPerSample();
}
int64_t Scene::stepsPerSample() const {
  return std::max<int64_t>(1, std::llround(sample_every / (gammaDot() * dt())));
}

std::vector<std::string> checkSceneConsistency(const Scene& s) {
  std::vector<std::string> errors;
  auto fail = [&](const std::string& m) { errors.push_back(m); };
  if (s.size_distribution == SizeDistribution::Uniform && !(s.d_min <= s.d_max)) {
    std::ostringstream m;
    m << "fields 'd_min' (" << s.d_min << ") and 'd_max' (" << s.d_max
      << ") are inconsistent: d_min must not exceed d_max";
    fail(m.str());
  }
  if (s.sample_every * 2 > s.strain) {
    std::ostringstream m;
    m << "fields 'strain' (" << s.strain << ") and 'sample_every' (" << s.sample_every
      << ") are inconsistent: the run must cover at least two samples";
    fail(m.str());
  }
  if (s.error_block < s.sample_every) {
    fail(
        "fields 'error_block' and 'sample_every' are inconsistent: a block must hold at least "
        "one sample");
  }
  if (s.transient_block < s.sample_every) {
    fail(
        "fields 'transient_block' and 'sample_every' are inconsistent: a block must hold at "
        "least one sample");
  }
  // A direct start places the disks at initial_phi: a tiny value asks for an astronomically
  // large box (initial_phi = 1e-300 crashed the first neighbour rebuild).
  if (s.preparation == Preparation::Direct && s.initial_phi > 0 && s.initial_phi < 0.05) {
    std::ostringstream m;
    m << "field 'initial_phi' (" << s.initial_phi
      << ") is too loose for a direct start: use 0 (the estimated flow phi) or at least 0.05";
    fail(m.str());
  }
  if (s.Lx > 0 && s.Lx < 4.0 * 1.5) {
    fail(
        "field 'Lx' must be at least 6 D (or 0 for automatic): periodic images must not "
        "interact twice");
  }
  if (s.boundary == BoundaryKind::LeesEdwards && s.preparation != Preparation::Direct) {
    fail(
        "fields 'boundary' (\"lees_edwards\") and 'preparation' are inconsistent: a "
        "Lees-Edwards box has no floor to sediment onto; use preparation \"direct\"");
  }
  if (s.inertial() && s.boundary == BoundaryKind::LeesEdwards)
    fail(
        "fields 'integrator' (\"inertial\") and 'boundary' (\"lees_edwards\") cannot be combined "
        "yet: the inertial mode is tested between walls only");
  if (!s.inertial() && (s.density != Scene{}.density || s.restitution != Scene{}.restitution))
    fail(
        "fields 'density' and 'restitution' apply only with integrator \"inertial\" (the "
        "scene's integrator is \"overdamped_explicit\")");
  return errors;
}

double estimatedMemoryBytes(const Scene& s) {
  // Per disk: ~24 doubles of particle data and references, ~4 neighbour pairs of ~40 bytes with
  // their contact state, cell list and history-transfer buffers. Wall grains add ~2 sqrt(N).
  const double perDisk = 24 * 8 + 4 * 40 + 64;
  const double disks = static_cast<double>(s.N) * 1.15 + 4.0 * std::sqrt(static_cast<double>(s.N));
  return disks * perDisk * 2.0;  // x2: rebuild keeps the old list while building the new one
}

}  // namespace shearlab
