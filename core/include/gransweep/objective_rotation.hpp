// Keeps a spring vector that lives in the contact's tangent plane attached to the contact
// as the pair moves (objectivity). Each step: project onto the new tangent plane, turn
// it by the mean spin of the two particles about n, and restore its length. Projection
// alone shortens the vector and leaks stored energy (a known LIGGGHTS pitfall); ignoring
// the spin about n makes the law depend on the observer's rotation (a LAMMPS pitfall).
#pragma once

#include <cmath>

#include "gransweep/vec.hpp"

namespace gransweep {

// n: current unit normal; spin_angle: 0.5 (w_A + w_B) . n * dt.
[[gnu::always_inline]] inline void rotate_with_contact(Vec3& s, const Vec3& n, double spin_angle) {
  const double norm2 = s.squaredNorm();
  if (norm2 == 0.0) return;
  Vec3 turned = s - s.dot(n) * n;
  turned += spin_angle * n.cross(turned);
  const double turned2 = turned.squaredNorm();
  s = turned2 > 0 ? Vec3(turned * std::sqrt(norm2 / turned2)) : Vec3::Zero();
}

}  // namespace gransweep
