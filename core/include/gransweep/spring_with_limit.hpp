// Incremental spring with a Coulomb-type limit, shared by the tangential force (paper
// eq. 14) and the rolling and twisting moments (eq. 15):
//
//   trial = s - k * increment;   |trial| <= limit ? s = trial : s = limit * trial / |trial|
//
// The cut back to the limit is where the energy goes: dissipation = work - change of
// k-spring energy |s|^2 / (2k), booked by the caller from the same values.
#pragma once

#include <cmath>

#include "gransweep/vec.hpp"

namespace gransweep {

// Returns true when the spring slides (was capped this step).
inline bool update_spring_with_limit(Vec3& s, const Vec3& increment, double k, double limit) {
  s -= k * increment;
  const double norm2 = s.squaredNorm();
  if (norm2 <= limit * limit) return false;
  s *= limit / std::sqrt(norm2);
  return true;
}

inline bool update_spring_with_limit(double& s, double increment, double k, double limit) {
  s -= k * increment;
  if (std::abs(s) <= limit) return false;
  s = std::copysign(limit, s);
  return true;
}

inline double spring_energy(const Vec3& s, double k) {
  return k > 0 ? s.squaredNorm() / (2 * k) : 0;
}
inline double spring_energy(double s, double k) {
  return k > 0 ? s * s / (2 * k) : 0;
}

}  // namespace gransweep
