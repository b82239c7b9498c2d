#include "engine/scene/scene_schema.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <limits>
#include <type_traits>

namespace shearlab {
namespace {

std::string formatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

template <typename Member>
FieldSpec number(std::string name, Member Scene::*m, std::string unit, std::string description,
                 double min, double max, bool minExclusive = false) {
  FieldSpec f;
  f.name = std::move(name);
  f.type = std::is_integral_v<Member> ? FieldType::Integer : FieldType::Number;
  f.unit = std::move(unit);
  f.description = std::move(description);
  f.min = min;
  f.max = max;
  f.minExclusive = minExclusive;
  f.getNumber = [m](const Scene& s) { return static_cast<double>(s.*m); };
  f.setNumber = [m](Scene& s, double v) { s.*m = static_cast<Member>(v); };
  return f;
}

template <typename Enum>
FieldSpec choice(std::string name, Enum Scene::*m, const std::vector<std::string>& names,
                 std::string description) {
  FieldSpec f;
  f.name = std::move(name);
  f.type = FieldType::Choice;
  f.description = std::move(description);
  f.choices = names;
  f.getText = [m, names](const Scene& s) { return names.at(static_cast<size_t>(s.*m)); };
  f.setText = [m, names](Scene& s, const std::string& v) {
    auto it = std::find(names.begin(), names.end(), v);
    s.*m = static_cast<Enum>(it - names.begin());
  };
  return f;
}

FieldSpec boolean(std::string name, bool Scene::*m, std::string description) {
  FieldSpec f;
  f.name = std::move(name);
  f.type = FieldType::Boolean;
  f.description = std::move(description);
  f.getNumber = [m](const Scene& s) { return s.*m ? 1.0 : 0.0; };
  f.setNumber = [m](Scene& s, double v) { s.*m = v != 0.0; };
  return f;
}

FieldSpec text(std::string name, std::string Scene::*m, std::string description) {
  FieldSpec f;
  f.name = std::move(name);
  f.type = FieldType::Text;
  f.description = std::move(description);
  f.affectsResults = false;
  f.getText = [m](const Scene& s) { return s.*m; };
  f.setText = [m](Scene& s, const std::string& v) { s.*m = v; };
  return f;
}

FieldSpec noHash(FieldSpec f) {
  f.affectsResults = false;
  return f;
}

// Fields a running simulation can take a new value of between two steps.
FieldSpec hashedWhenSet(FieldSpec f) {
  f.affectsResults = true;
  f.hashedWhenSet = true;
  return f;
}

FieldSpec affineCap(FieldSpec f) {
  f.alsoHashedWhen = [](const Scene& s) { return s.dt() < s.contactDt(); };
  return f;
}

FieldSpec live(FieldSpec f) {
  f.editable = true;
  return f;
}

std::vector<FieldSpec> makeFields() {
  return {
      live(text("description", &Scene::description, "One line saying what the scene shows.")),
      hashedWhenSet(
          text("schedule", &Scene::schedule,
               "Live edits at set shear strains, as a run in stages: \"STRAIN FIELD=VALUE; "
               "...\", e.g. \"6 J=0.01; 12 J=0.003\" (strains increasing, within the run; "
               "live fields only). Each is applied, and logged, as the strain passes it.")),
      number("N", &Scene::N, "disks", "Number of free disks (wall grains are extra).", 2, 5e7),
      number("seed", &Scene::seed, "-", "Random seed for sizes and initial positions.", 0,
             9007199254740992.0),
      live(number("mu_p", &Scene::mu_p, "-",
                  "Particle friction coefficient (Coulomb cap |f_T| <= mu_p f_N). 0 switches "
                  "tangential forces and torques off entirely.",
                  0, 100)),
      live(number("J", &Scene::J, "-",
                  "Imposed viscous number eta0 gamma_dot / p (= gamma_dot here).", 0, 10, true)),
      live(number("Delta", &Scene::Delta, "-", "Stiffness as relative deformation p / k_n.", 1e-6,
                  0.1)),
      live(number("strain", &Scene::strain, "-",
                  "Total shear strain after preparation (the most, with until_steady).", 0, 1e6,
                  true)),
      live(
          boolean("until_steady", &Scene::until_steady,
                  "Stop as soon as the steady-state criterion is met (strain is then a maximum).")),
      live(
          number("dt_factor", &Scene::dt_factor, "-",
                 "Time step in units of the contact time: dt = dt_factor eta0 c_d / k_n. At most 1 "
                 "with an explicit integrator (stable below ~0.36) unless adaptive_dt splits it "
                 "into substeps; overdamped_implicit takes larger steps (preparation then steps "
                 "at 0.1).",
                 0, 1000, true)),
      // Hashed when set or where the cap binds: a scene whose step it changed gets a new hash,
      // so a run made before the cap is not resumed with another step; the others keep theirs.
      affineCap(hashedWhenSet(live(number(
          "max_affine_step", &Scene::max_affine_step, "Delta D",
          "Cap on the shear step: the affine displacement per step between neighbours one D "
          "apart, gamma_dot dt D, stays below this many overlap scales Delta D (binds at large J).",
          0, 100, true)))),
      hashedWhenSet(live(boolean(
          "adaptive_dt", &Scene::adaptive_dt,
          "Adaptive shear step: each step of dt is filled with equal substeps, so that the fastest "
          "disk moves at most adaptive_displacement Delta D per substep and, with the explicit "
          "and inertial steps, dt lambda_max stays at most adaptive_stability (lambda_max of the "
          "contacts in touch, from a warm-started power iteration; the inertial one counts the "
          "disks' mass). dt_factor is then the longest step, and may exceed 1 explicitly."))),
      hashedWhenSet(live(
          number("adaptive_displacement", &Scene::adaptive_displacement, "Delta D",
                 "Adaptive step: the largest non-affine displacement of a disk's contact point per "
                 "substep, in overlap scales Delta D (predicted from the last substep's speeds).",
                 0, 100, true))),
      hashedWhenSet(live(number(
          "adaptive_stability", &Scene::adaptive_stability, "-",
          "Adaptive explicit or inertial step: dt lambda_max of a substep, lambda_max from the "
          "contacts at the start of its step (the explicit step is unstable above 2, and contacts "
          "switching within a step raise lambda_max by up to ~30%; at most 1 every overdamped "
          "mode decays without overshooting; the inertial step counts the masses, and with "
          "restitution below 1 keeps the same margin with its dashpots).",
          0, 1.5, true))),
      number("aspect", &Scene::aspect, "-", "Box shape L_x / H when Lx is 0.", 0.05, 20),
      number("Lx", &Scene::Lx, "D", "Periodic box width; 0 means from N and aspect.", 0, 1e6),
      choice("size_distribution", &Scene::size_distribution, {"uniform", "bidisperse"},
             "Disk diameters: uniform in [d_min, d_max] or two sizes."),
      number("d_min", &Scene::d_min, "D", "Smallest diameter (uniform; rescaled to mean D = 1).",
             0.05, 10, true),
      number("d_max", &Scene::d_max, "D", "Largest diameter (uniform; rescaled to mean D = 1).",
             0.05, 10, true),
      number("size_ratio", &Scene::size_ratio, "-", "Large / small diameter (bidisperse).", 1, 10),
      number("large_fraction", &Scene::large_fraction, "-",
             "Number fraction of large disks (bidisperse).", 0, 1),
      number("wall_thickness", &Scene::wall_thickness, "D",
             "Thickness of each rough wall's strip of frozen grains.", 0.5, 5),
      live(number("wall_drag", &Scene::wall_drag, "-",
                  "Top wall drag eta_w in units of eta0 c_d N_topwall.", 1e-3, 1e3)),
      live(number("bulk_margin", &Scene::bulk_margin, "D",
                  "Bulk statistics use disks at least this far from the wall surfaces.", 0, 1e3)),
      choice("preparation", &Scene::preparation, {"sediment", "direct"},
             "direct: place the disks between the walls at initial_phi and relax the overlaps "
             "at fixed gap (steps independent of N); sediment: settle under gravity onto a "
             "floor, then build walls (the study's protocol; cost grows like the gap squared)."),
      choice("initial_layout", &Scene::initial_layout, {"lattice", "random"},
             "Initial placement for direct preparation: jittered lattice or uniform random."),
      number("initial_phi", &Scene::initial_phi, "-",
             "Packing fraction of the direct start (overlaps allowed); 0: the flow's packing "
             "fraction estimated from J and mu_p, slightly looser.",
             0, 0.95),
      number("sediment_overlap", &Scene::sediment_overlap, "D",
             "Gravity during sedimentation, as the overlap it would cause at the bottom.", 1e-4,
             0.2),
      live(number("prep_max_displacement", &Scene::prep_max_displacement, "D",
                  "Cap on any disk's displacement per step while preparing.", 1e-4, 0.5)),
      live(number("preshear_strain", &Scene::preshear_strain, "-",
                  "Start-up pre-shear: the first strain of shear during which the gap follows the "
                  "pressure affinely (a barostat), so the packing reaches its flowing density in "
                  "a strain or two; never part of a steady window. 0: none.",
                  0, 1e4)),
      live(number("preshear_rate", &Scene::preshear_rate, "-",
                  "Barostat of the pre-shear: d ln H / d strain = preshear_rate (p_top - p) / p.",
                  1e-3, 10, true)),
      choice("integrator", &Scene::integrator,
             {"overdamped_explicit", "inertial", "overdamped_implicit"},
             "Time integration scheme: overdamped_explicit (force balance, the study's model), "
             "inertial (disks with mass, leapfrog with implicit drag, restitution e; "
             "preparation stays overdamped) or overdamped_implicit (the force balance with "
             "linearised contact forces at the end of the step: stable at any dt_factor; "
             "walls only)."),
      hashedWhenSet(choice("implicit_solver", &Scene::implicit_solver, {"cg", "cholesky"},
                           "Implicit: the linear solver of each step, conjugate gradient "
                           "(warm-started) or sparse Cholesky.")),
      hashedWhenSet(number("implicit_tolerance", &Scene::implicit_tolerance, "-",
                           "Implicit, cg: relative residual |b - A u| / |b| at which each solve "
                           "stops (the force balance to that share of the forces), at steps of "
                           "up to one contact time; a longer step, whose own error is larger, "
                           "loosens it in proportion, by at most 20x and to at most 2e-2.",
                           1e-14, 1e-2)),  // looser fails at small steps (docs/accuracy.md)
      hashedWhenSet(number("implicit_rounds", &Scene::implicit_rounds, "-",
                           "Implicit: the most solves per step that settle the contacts' states "
                           "(touching, sticking, sliding); a contact the last solve still "
                           "contradicts is left to the next force pass.",
                           1, 20)),
      // Added with the inertial mode: hashed only when set, so older scenes keep their hashes.
      hashedWhenSet(number("density", &Scene::density, "eta0^2/(p D^2)",
                           "Inertial: disk mass per area rho (mass rho pi R^2); St = rho "
                           "gamma_dot D^2 / eta0.",
                           0, 1e9, true)),
      hashedWhenSet(number("restitution", &Scene::restitution, "-",
                           "Inertial: normal restitution coefficient e of a binary collision "
                           "(a dashpot on the normal spring; 1: elastic).",
                           0, 1, true)),
      choice("boundary", &Scene::boundary, {"walls", "lees_edwards"},
             "Boundary conditions: rough walls at imposed shear rate and pressure, or a fully "
             "periodic Lees-Edwards box (bulk shear) whose height follows the pressure."),
      hashedWhenSet(live(number(
          "barostat_rate", &Scene::barostat_rate, "-",
          "Lees-Edwards box barostat: d ln H / d strain = barostat_rate (p_measured - p) / p.",
          1e-3, 10, true))),
      live(number("skin", &Scene::skin, "D",
                  "Verlet skin of the neighbour list (speed only; results do not depend on it).",
                  0.01, 2, false)),
      live(number("sample_every", &Scene::sample_every, "-", "Strain between logged samples.", 0,
                  1e3, true)),
      // Not hashed: it adds log keys but changes no trajectory, and every existing scene keeps
      // its hash (and its regression reference).
      live(noHash(
          number("rigidity_every", &Scene::rigidity_every, "-",
                 "Strain between rigid-cluster analyses (the pebble game; log keys rigid_*), "
                 "made at the sample nearest each multiple. 0: off (the keys are null).",
                 0, 1e3))),
      live(number("transient_block", &Scene::transient_block, "-",
                  "Block length (strain) for detecting the end of the start-up transient.", 0, 1e4,
                  true)),
      live(number("error_block", &Scene::error_block, "-",
                  "Block length (strain) for the error bars of steady-state means.", 0, 1e4, true)),
      live(number("max_overlap", &Scene::max_overlap, "D",
                  "The run stops with a diagnosis if any overlap h / D exceeds this.", 1e-6, 1)),
      live(noHash(number("checkpoint_seconds", &Scene::checkpoint_seconds, "s",
                         "Wall-clock seconds between checkpoints.", 1, 1e7))),
  };
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string FieldSpec::rangeText() const {
  switch (type) {
    case FieldType::Integer:
      return "an integer in [" + formatNumber(min) + ", " + formatNumber(max) + "]";
    case FieldType::Number:
      return std::string("a number in ") + (minExclusive ? "(" : "[") + formatNumber(min) + ", " +
             formatNumber(max) + "]";
    case FieldType::Text:
      return "a string";
    case FieldType::Boolean:
      return "true or false";
    case FieldType::Choice: {
      std::string s = "one of";
      for (size_t i = 0; i < choices.size(); ++i) s += (i ? ", \"" : " \"") + choices[i] + "\"";
      return s;
    }
  }
  return "";
}

std::string FieldSpec::valueText(const Scene& s) const {
  if (type == FieldType::Integer || type == FieldType::Number) return formatNumber(getNumber(s));
  if (type == FieldType::Boolean) return getNumber(s) != 0 ? "true" : "false";
  return "\"" + getText(s) + "\"";
}

std::string FieldSpec::defaultText() const {
  return valueText(Scene{});
}

const std::vector<FieldSpec>& sceneFields() {
  static const std::vector<FieldSpec> fields = makeFields();
  return fields;
}

const FieldSpec* findField(const std::string& name) {
  for (const auto& f : sceneFields())
    if (f.name == name) return &f;
  return nullptr;
}

std::string nearestFieldName(const std::string& name) {
  // Edit distance, with a half-point bonus for names the key begins (mu -> mu_p, not N).
  std::string best;
  double bestScore = std::numeric_limits<double>::max();
  size_t bestDistance = 0;
  for (const auto& f : sceneFields()) {
    const size_t d = editDistance(name, f.name);
    const bool prefix = f.name.compare(0, name.size(), name) == 0;
    const double score = static_cast<double>(d) - (prefix ? 0.5 : 0.0);
    if (score < bestScore) bestScore = score, best = f.name, bestDistance = d;
  }
  const size_t allowed = std::max<size_t>(2, name.size() / 2);
  return bestDistance <= allowed ? best : "";
}

}  // namespace shearlab
