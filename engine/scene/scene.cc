#include "engine/scene/scene.h"

#include <algorithm>
#include <sstream>

namespace shearlab {

// An explicit shear refuses dt_factor above this (the schema's range before the implicit step).
constexpr double kLargestExplicitDtFactor = 1.0;
// An implicit or adaptive scene prepares at the default step when its own is larger.
constexpr double kImplicitPreparationDtFactor = 0.1;

double Scene::dt() const {
  const double gd = gammaDot();
  return gd > 0 ? std::min(contactDt(), max_affine_step * Delta / gd) : contactDt();
}

double Scene::preparationDt() const {
  if (!implicit() && !adaptive_dt) return contactDt();
  return std::min(dt_factor, kImplicitPreparationDtFactor) * kViscosity * kDragCoefficient / kn();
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
  if (s.implicit() && s.boundary == BoundaryKind::LeesEdwards)
    fail(
        "fields 'integrator' (\"overdamped_implicit\") and 'boundary' (\"lees_edwards\") cannot "
        "be combined yet: the implicit step is written for walls only");
  if (!s.implicit() && !s.adaptive_dt && s.dt_factor > kLargestExplicitDtFactor) {
    std::ostringstream m;
    m << "field 'dt_factor' (" << s.dt_factor << ") must be at most " << kLargestExplicitDtFactor
      << " with an explicit integrator (the explicit step is unstable beyond about 0.36); "
         "integrator \"overdamped_implicit\" takes larger steps, and adaptive_dt splits a "
         "larger one into stable substeps";
    fail(m.str());
  }
  if (!s.adaptive_dt && (s.adaptive_displacement != Scene{}.adaptive_displacement ||
                         s.adaptive_stability != Scene{}.adaptive_stability))
    fail(
        "fields 'adaptive_displacement' and 'adaptive_stability' apply only with "
        "'adaptive_dt': true");
  if (!s.implicit() && (s.implicit_solver != Scene{}.implicit_solver ||
                        s.implicit_tolerance != Scene{}.implicit_tolerance ||
                        s.implicit_rounds != Scene{}.implicit_rounds))
    fail(
        "fields 'implicit_solver', 'implicit_tolerance' and 'implicit_rounds' apply only with "
        "integrator "
        "\"overdamped_implicit\"");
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
