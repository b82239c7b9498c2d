// Where the accuracy map measured a faster way to the same steady state than the scene's own
// settings (docs/accuracy.md "How long a point at J = 1e-4 takes"): the implicit step with
// adaptive substeps, for a fixed explicit overdamped scene between walls at J <= 1e-3, where
// the explicit step's contact time makes the steps per strain grow like 1 / J.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

struct FasterRoute {
  std::vector<std::string> assignments;  // "integrator=overdamped_implicit", ...
  Scene scene;                           // the scene with them applied (and validated)
  std::string measured;                  // what the map measured of the route, and where
};

// None where the map measured no gain or no comparison: J above 1e-3, another integrator or
// an adaptive step already, a finer dt_factor than the default 0.1 it was compared with, a
// Lees-Edwards box (the implicit step is written for walls), a schedule (J varies).
std::optional<FasterRoute> fasterRoute(const Scene& s);

// "--set integrator=overdamped_implicit --set adaptive_dt=true ...".
std::string setFlags(const std::vector<std::string>& assignments);
// The two lines a run's start prints under its estimate, without the route's own price:
// "faster: --set ... (`shearlab estimate` prices it here)" and "the route, measured at ...".
std::vector<std::string> routeNotice(const FasterRoute& route);

}  // namespace shearlab
