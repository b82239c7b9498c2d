// Lees-Edwards bulk shear at constant pressure (docs/physics.md, "Lees-Edwards box"). The box
// reuses WallState: yBottom = 0 is the affine origin, yTop = H the box height, topShift the
// image offset, topVx = U = gamma_dot H the image velocity, topVy = dH/dt, drag = eta_box.
// Stress: the contact virial, sigma = -sum r_y f_x / A, p = sum r_y f_y / A (the drag about the
// affine flow has zero mean in the bulk; the force across the seam y = H would add the drag
// moment sum y_i F_i / A, whose mean with wrapped y is a diffusion artefact, see physics.md).
// Barostat: eta_box dH/dt = (p - p_imposed) L_x, the grains following affinely, V^a_y = y H'/H.
// P_ext is the work of the image row, -(U, H') . F_seam, so P_ext = D_visc + D_cont per step.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/physics/boundaries.h"
#include "engine/physics/contacts.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/rng.h"
#include "engine/scene/scene.h"

namespace shearlab {

class LeesEdwards final : public Boundary {
 public:
  // The list and law are the owner's and outlive this object (Simulation's members).
  LeesEdwards(double pressure, const NeighborList* list, const ContactLaw* law)
      : pressure_(pressure), list_(list), law_(law) {}
  double affineOrigin(const State& s) const override { return s.walls.yBottom; }
  // The virial stress as the top wall's force (bottom = minus top), U = gamma_dot H, and the
  // barostat's dH/dt; the seam force kept for the power.
  WallForces imposeVelocities(State& s, double gammaDot) override;
  double externalPower(const State& s, const WallForces& f) const override;
  void advance(State& s, double dt) override;
  void reindex(const State& s) override;  // collects the seam pairs
  const std::vector<int32_t>& drivenGrains() const override { return noGrains_; }  // no walls

 private:
  double pressure_;
  const NeighborList* list_;
  const ContactLaw* law_;
  std::vector<int32_t> seam_;  // pair indices with imageY != 0
  std::vector<int32_t> noGrains_;
  double seamX_ = 0, seamY_ = 0;  // force across the seam this step (on the images)
};

// eta_box for d ln H / d strain = rate (p_measured - p) / p: p L_x / (H gamma_dot rate).
double leesEdwardsBoxDrag(const Scene& s, const State& st);
// All N disks at directStartPhi, uniform random in a periodic box of L_x x H (no wall strips);
// the box state (H, offset 0, at rest) in st.walls.
void placeLeesEdwards(State& st, const Scene& s, Rng& rng);

}  // namespace shearlab
