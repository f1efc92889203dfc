// Stable time-step estimate over every spring that acts (docs/physics.md, section 1).
//
// For each mode the characteristic time sqrt(inertia / stiffness) of the lightest
// particle on that spring alone:
//   normal      sqrt(m_min / K_u)            (unload branch, the stiffest normal slope)
//   tangential  sqrt(m_min / (3.5 K_s))      (contact-point mass of a sphere: m / (1 + m R^2 / I))
//   rolling     sqrt(I_min / K_r)
//   twisting    sqrt(I_min / K_tw)
// The stable step is the smallest of these. Velocity Verlet on one spring is stable to
// 2 sqrt(m/K); a pair of equal particles to sqrt(2) sqrt(m/K); so this estimate keeps
// a margin for the stiffening by several contacts of a dense packing.
#pragma once

#include <string>
#include <vector>

#include "gransweep/contact_params.hpp"
#include "gransweep/particles.hpp"

namespace gransweep {

struct ModeTime {
  std::string mode;  // "normal", "tangential", "rolling", "twisting"
  double seconds;
};

struct StableStep {
  double dt;                    // the smallest of the mode times (s)
  std::string limiting_mode;    // which spring sets it
  std::vector<ModeTime> modes;  // every acting mode, for the log
};

StableStep estimate_stable_step(const ContactParams& contact, const Particles& particles);

}  // namespace gransweep
