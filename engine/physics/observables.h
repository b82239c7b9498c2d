// Per-sample observables of docs/physics.md. Energies and wall stresses are means over every
// step of the interval since the previous sample; structural and kinematic quantities (phi, L,
// chi, ...) are taken at the sample's step over the bulk slab (>= bulk_margin from the walls).
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/physics/contacts.h"
#include "engine/physics/integrators.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/state.h"

namespace shearlab {

// Sums over the steps of one sampling interval.
struct IntervalSums {
  int64_t steps = 0;
  double P_ext = 0, D_visc = 0, topX = 0, topY = 0, bottomX = 0, bottomY = 0, gap = 0;
  // Inertial mode. kineticRate sums each step's kinetic energy change over its own dt, so the
  // interval mean closes the balance like the powers do, even across a live edit of dt.
  double D_coll = 0, D_int = 0, kineticRate = 0;
  void add(const StepRecord& r, double stepDt);
};

struct Sample {
  int64_t step = 0;
  double time = 0, strain = 0;
  double H = 0;                        // gap y_t - y_b, interval mean
  double sigma = 0, sigma_bottom = 0;  // shear stress from the top / bottom wall
  double p = 0, p_bottom = 0;          // normal stress on the top / bottom wall
  double mu = 0, J = 0;
  double phi = 0, L = 0, L_T = 0, L_R = 0, chi = 0, z = 0;
  double P_ext = 0, D_visc = 0, D_slid = 0, D_roll = 0, D_normal = 0;
  double energy_residual = 0;  // |P_ext - D_visc - D_slid - D_roll| / P_ext
  double gamma_dot = 0;        // imposed shear rate of the interval
  double Omega = 0;            // sheared area L_x H, interval mean
  // Normalised dissipations D~ = D / (Omega p gamma_dot) with this sample's measured p; in a
  // steady state mu = D~_visc + D~_cont (D_cont = D_slid + D_roll).
  double Dt_visc = 0, Dt_slid = 0, Dt_roll = 0, Dt_cont = 0;
  double cont_visc_ratio = 0;  // D_cont / D_visc: the regime criterion (1 on the boundary)
  double preshear = 0;         // 1 while the start-up pre-shear runs (never a steady window)
  double overlap_max = 0, overlap_mean = 0;
  double omega_mean = 0;  // mean angular velocity of bulk disks
  double contacts = 0, bulk_disks = 0, bulk_contacts = 0, sliding_contacts = 0;
  // Pebble-game rigid clusters (analysis/rigidity.h), only at samples where the scene's
  // rigidity_every asks: NaN otherwise. The share is of all free disks (clusters run into the
  // wall layers, so a bulk-slab share would cut them).
  double rigid_clusters = NAN;       // clusters with >= 3 free disks
  double rigid_largest_share = NAN;  // free disks of the largest cluster / free disks
  double rigid_spanning = NAN;       // 1 if one cluster contains both walls
  double rigid_rotation = NAN;       // clusters >= 10 disks: (Omega + gamma_dot/2) / gamma_dot
  // Inertial mode (engine/physics/inertial_observables.h); NaN in overdamped runs.
  double I = NAN, St = NAN;            // inertial number gamma_dot D sqrt(rho/p), St = I^2 / J
  double E_kin = NAN, E_kin_na = NAN;  // kinetic energy: lab frame, relative to the affine flow
  double dEkin_dt = NAN;               // interval mean of each step's E_kin change / its dt
  // The dashpots' dissipation; the scheme's own term (leapfrog or implicit).
  double D_coll = NAN, D_int = NAN;
  double Dt_coll = NAN;  // D_coll / (Omega p gamma_dot)

  // Every field by its log name, in log order (the JSONL writer and the averages use this).
  std::vector<std::pair<const char*, double>> fields() const;
  void set(const std::string& name, double value);
};

// Names of the observables whose steady-state mean is an rms (block value = sqrt(<x^2>)).
bool isRmsObservable(const std::string& name);

struct SampleInputs {
  const State* state;
  const NeighborList* neighbors;
  double kn;
  bool friction;
  double gammaDot;
  double dt;
  double bulkMargin;
  bool preshear = false;
  bool periodicY = false;     // Lees-Edwards: the bulk is the whole box, seam pairs via images
  double density = 0;         // > 0: inertial mode (disk mass rho pi R^2)
  bool implicitStep = false;  // overdamped_implicit: D_int is the scheme's own term
};

Sample measureSample(const SampleInputs& in, const IntervalSums& interval,
                     const ContactPower& intervalContacts);

// Area of a disk of radius r centred at yc that lies between heights lo and hi.
double diskAreaInSlab(double yc, double r, double lo, double hi);

}  // namespace shearlab
