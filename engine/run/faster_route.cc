#include "engine/run/faster_route.h"

#include <cmath>

#include "engine/io/preset.h"

namespace shearlab {
namespace {

// The map's fast route at J = 1e-4 (presets/sweep-implicit-fast.json, "Fewer instructions per
// iteration"): substeps of at most 5 overlap scales from a longest step of dt_factor 30.
const std::vector<std::string> kImplicitRoute = {"integrator=overdamped_implicit",
                                                 "adaptive_dt=true", "dt_factor=30",
                                                 "adaptive_displacement=5"};
constexpr double kLargestRouteJ = 1e-3 * (1 + 1e-9);  // the J = 1e-3 map, not its rounding

}  // namespace

std::optional<FasterRoute> fasterRoute(const Scene& s) {
  // The map compared the route with the explicit step at its default dt_factor: a finer step
  // chosen for its accuracy is not what it measured.
  if (s.integrator != IntegratorKind::OverdampedExplicit || s.adaptive_dt ||
      s.boundary != BoundaryKind::Walls || !s.schedule.empty() || !(s.J <= kLargestRouteJ) ||
      s.dt_factor < Scene{}.dt_factor)
    return std::nullopt;
  FasterRoute route{kImplicitRoute, s, ""};
  try {
    applyOverrides(route.scene, route.assignments);
  } catch (const std::exception&) {  // a scene the route's fields do not combine with
    return std::nullopt;
  }
  // The nearer of the two measured J, in log J.
  if (s.J <= std::sqrt(1e-4 * 1e-3))
    route.measured =
        "measured at J = 1e-4 (mu_p 0.5, 1,000 disks, Delta 1e-3): 11.2x less wall time for a "
        "whole run than the fixed explicit step at dt_factor 0.1, mu, phi and L within 1.4 "
        "standard errors of that step's over six seeds";
  else
    route.measured =
        "measured at J = 1e-3 (1,000 disks, Delta 1e-3, one seed): 5.0x less wall time than "
        "the fixed explicit step at dt_factor 0.1 with friction (mu_p 0.5: mu and phi within "
        "one standard error), 7.5x without (mu_p 0: phi within 0.7 standard errors, mu 7% "
        "higher over three seeds, within the slow wandering of mu at that J)";
  if (s.J < 1e-4 * (1 - 1e-9)) route.measured += "; not measured below J = 1e-4";
  route.measured +=
      " (docs/accuracy.md \"How long a point at J = 1e-4 takes\" and \"Fewer instructions per "
      "iteration\")";
  return route;
}

std::string setFlags(const std::vector<std::string>& assignments) {
  std::string flags;
  for (const std::string& a : assignments) flags += (flags.empty() ? "--set " : " --set ") + a;
  return flags;
}

std::vector<std::string> routeNotice(const FasterRoute& route) {
  return {"faster: " + setFlags(route.assignments) + " (`shearlab estimate` prices it here)",
          "the route, " + route.measured};
}

}  // namespace shearlab
