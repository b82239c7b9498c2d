// The regression reference (as LAMMPS keeps one per force style): a fixed small frictional
// scene whose forces, torques, stresses and state after set-up and after 100 shear steps are
// stored in tests/data/regression_reference.json. Shared by the test that compares against
// the file and by the tool that rewrites it (shearlab_regression_reference --write ...).
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/io/preset.h"
#include "engine/physics/simulation.h"

namespace shearlab::regression {

inline constexpr int kSteps = 100;
// Relative to the largest magnitude of each group of numbers (every array, every object of
// scalars): far above round-off reordering (~1e-15 over these steps), far below any change
// of the model or of the order of the step.
inline constexpr double kTolerance = 1e-9;
inline const char kFile[] = "tests/data/regression_reference.json";
inline const char kRegenerate[] =
    "build-rel/tests/shearlab_regression_reference --write tests/data/regression_reference.json";

// 40 frictional disks between rough walls, sheared at J = 0.05: a few dozen disks, every
// kind of contact (free-free, free-wall, rolling and sliding) and both walls loaded.
inline Scene scene() {
  Scene s;
  s.name = "regression";
  s.N = 40;
  s.mu_p = 0.5;
  s.J = 0.05;
  s.Delta = 1e-3;
  s.strain = 1.0;
  s.seed = 7;
  s.preparation = Preparation::Direct;
  s.initial_phi = 0.8;
  s.bulk_margin = 1.0;
  s.transient_block = 0.2;
  s.error_block = 0.1;
  return s;
}

// Everything the step computes, in stable id order, x wrapped into the box.
inline nlohmann::json record(const Simulation& sim) {
  const State& s = sim.state();
  const Particles& p = s.p;
  const size_t n = p.size();
  std::vector<double> x(n), y(n), vx(n), vy(n), w(n), fx(n), fy(n), tq(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(p.id[i]);
    x[k] = p.x[i] - s.Lx * std::floor(p.x[i] / s.Lx);
    y[k] = p.y[i], vx[k] = p.vx[i], vy[k] = p.vy[i], w[k] = p.w[i];
    fx[k] = p.fx[i], fy[k] = p.fy[i], tq[k] = p.tq[i];
  }
  int64_t contacts = 0, sliding = 0;
  for (const PairState& pk : sim.neighbors().pairs)
    if (pk.fn > 0) ++contacts, sliding += pk.sliding;
  const StepRecord& r = sim.lastStep();
  const ContactPower c = sim.lastStepContactPower();
  nlohmann::json j;
  j["step"] = s.step;
  j["contacts"] = contacts;
  j["sliding_contacts"] = sliding;
  j["walls"] = {{"y_bottom", s.walls.yBottom},
                {"y_top", s.walls.yTop},
                {"top_vx", s.walls.topVx},
                {"top_vy", s.walls.topVy},
                {"top_shift", s.walls.topShift}};
  j["stress"] = {{"sigma", -r.walls.topX / s.Lx},
                 {"sigma_bottom", r.walls.bottomX / s.Lx},
                 {"p", r.walls.topY / s.Lx},
                 {"p_bottom", -r.walls.bottomY / s.Lx}};
  j["power"] = {{"P_ext", r.P_ext},
                {"D_visc", r.D_visc},
                {"D_normal", c.normal},
                {"D_slid", c.sliding},
                {"D_roll", c.rolling}};
  j["x"] = x, j["y"] = y, j["vx"] = vx, j["vy"] = vy, j["w"] = w;
  j["fx"] = fx, j["fy"] = fy, j["tq"] = tq;
  return j;
}

// The two stages of the reference, computed with `threads` threads.
inline nlohmann::json compute(int threads) {
  Simulation sim(scene(), threads);
  sim.finishPreparation();
  nlohmann::json out;
  out["after_setup"] = record(sim);
  sim.advance(kSteps);
  out["after_100_steps"] = record(sim);
  return out;
}

inline double largestMagnitude(const nlohmann::json& group) {
  double m = 0;
  for (const auto& v : group)
    if (v.is_number_float()) m = std::max(m, std::abs(v.get<double>()));
  return m;
}

// Differences beyond the tolerance, one line each ("" when none). Integers must match.
inline void compare(const nlohmann::json& got, const nlohmann::json& want, const std::string& at,
                    std::vector<std::string>& out) {
  if (want.is_object() || want.is_array()) {
    if (!got.is_structured() || got.size() != want.size()) {
      out.push_back(at + ": shape differs");
      return;
    }
    const double scale = largestMagnitude(want);
    size_t k = 0;
    for (auto it = want.begin(); it != want.end(); ++it, ++k) {
      const std::string key = want.is_object() ? it.key() : std::to_string(k);
      const nlohmann::json& g = want.is_object() ? got.value(key, nlohmann::json()) : got[k];
      if (it->is_number_float()) {
        const double a = g.is_number() ? g.get<double>() : NAN, b = it->get<double>();
        if (!(std::abs(a - b) <= kTolerance * scale))
          out.push_back(at + "/" + key + ": " + std::to_string(a) + " vs reference " +
                        std::to_string(b) + " (relative to " + std::to_string(scale) + ": " +
                        std::to_string(std::abs(a - b) / scale) + ")");
      } else {
        compare(g, *it, at + "/" + key, out);
      }
    }
    return;
  }
  if (got != want) out.push_back(at + ": " + got.dump() + " vs reference " + want.dump());
}

}  // namespace shearlab::regression
