#include "engine/physics/wall_strips.h"

#include <algorithm>
#include <cmath>

#include "engine/physics/contacts.h"
#include "engine/physics/drag.h"
#include "engine/physics/integrators.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/prepare.h"

namespace shearlab {

std::vector<StripGrain> sedimentedStrip(const Scene& scene, double Lx, Rng& rng) {
  // A layer 1.5 D thicker than the strip, cut at the strip's thickness: the cut through the
  // packing leaves grains standing up to a radius proud, as rough as the study's walls cut
  // from a sediment; a settled free surface is smoother and lets the first layer slip.
  Scene thicker = scene;
  thicker.wall_thickness = scene.wall_thickness + 1.5;
  const size_t count = grainsPerWall(thicker, Lx);
  const auto d = drawDiameters(scene, count, rng);
  // A loose random layer two strips high, one height per stratum so that it settles evenly.
  State st;
  st.Lx = Lx;
  st.p.resize(count);
  const double area = expectedDiskArea(scene);
  const double height = 2.0 * static_cast<double>(count) * area / (0.8 * Lx);
  for (size_t k = 0; k < count; ++k) {
    st.p.x[k] = rng.uniform(0, Lx);
    st.p.y[k] = 0.5 * d[k] + (static_cast<double>(k) + rng.uniform(0, 1)) * height / count;
    st.p.R[k] = 0.5 * d[k];
    st.p.kind[k] = static_cast<uint8_t>(Kind::Free);
    st.p.id[k] = static_cast<int32_t>(k);
  }
  st.nFree = static_cast<int64_t>(count);
  // Frictional like the scene's grains, so the strip locks into the same rough surface.
  const ContactLaw law{scene.kn(), scene.kt(), scene.mu_p};
  const Sedimentation sed{sedimentationGravity(scene, st), scene.kn()};
  const double settleSpeed = sed.gravity * M_PI * 0.25 / translationalDrag();
  NeighborList nl;
  OverdampedExplicit integrator;
  StepInputs in;
  in.dt = scene.preparationDt();
  in.law = law;
  in.sedimentation = &sed;
  in.maxDisplacement = scene.prep_max_displacement;
  double maxDisp2 = INFINITY;
  for (int step = 0; step < 50000; ++step) {
    if (nl.stale(maxDisp2, 0.0, st.time)) nl.rebuild(st, scene.skin, law.friction());
    in.previousValid = step > 0;
    maxDisp2 = integrator.step(st, nl, nullptr, in).maxDisp2;
    if (step < 500 || step % 100) continue;
    double v2 = 0;
    for (size_t i = 0; i < count; ++i) v2 += st.p.vx[i] * st.p.vx[i] + st.p.vy[i] * st.p.vy[i];
    if (std::sqrt(v2 / count) < 0.01 * settleSpeed) break;
  }
  double lowest = INFINITY;
  for (size_t i = 0; i < count; ++i) lowest = std::min(lowest, st.p.y[i]);
  std::vector<StripGrain> out;
  for (size_t i = 0; i < count; ++i)
    if (st.p.y[i] < lowest + scene.wall_thickness)
      out.push_back({st.p.x[i] - Lx * std::floor(st.p.x[i] / Lx), st.p.y[i], st.p.R[i]});
  return out;
}

}  // namespace shearlab
