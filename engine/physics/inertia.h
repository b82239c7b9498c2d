// Disk inertia and the normal dashpot of the inertial mode (docs/physics.md, "Inertial
// dynamics"). A disk of radius R has mass m = rho pi R^2 (rho: mass per area) and moment of
// inertia (1/2) m R^2. The dashpot c_n u_N acting with the spring k_n h on a pair of reduced
// mass m_eff is a damped harmonic oscillator; for a restitution coefficient e
//   zeta = -ln e / sqrt(pi^2 + ln^2 e),  c_n = 2 zeta sqrt(k_n m_eff),
// so that the normal relative velocity after a collision is -e times the one before (the
// contact ends when the overlap returns to zero).
#pragma once
#include <cmath>

namespace shearlab {

inline double diskMass(double density, double R) {
  return density * M_PI * R * R;
}
inline double diskMomentOfInertia(double density, double R) {
  return 0.5 * diskMass(density, R) * R * R;
}

// Damping ratio of the normal oscillator that gives restitution e (0 < e <= 1).
inline double dampingRatio(double restitution) {
  const double l = std::log(restitution);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

// Reduced mass of a pair; a wall grain (mj <= 0: imposed motion) counts as infinitely heavy.
inline double reducedMass(double mi, double mj) {
  if (mi <= 0) return mj;
  if (mj <= 0) return mi;
  return mi * mj / (mi + mj);
}

inline double normalDamping(double zeta, double kn, double reducedMass) {
  return 2.0 * zeta * std::sqrt(kn * reducedMass);
}

}  // namespace shearlab
