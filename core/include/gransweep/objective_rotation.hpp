// Keeps a spring vector that lives in the contact's tangent plane attached to the contact
// as the pair moves (objectivity). Each step: project onto the new tangent plane, turn
// it by the mean spin of the two particles about n, and restore its length. Projection
// alone shortens the vector and leaks stored energy (a known LIGGGHTS pitfall); ignoring
// the spin about n makes the law depend on the observer's rotation (a LAMMPS pitfall).
#pragma once

#include "gransweep/lanes.hpp"

namespace gransweep {

// n: current unit normal; spin_angle: 0.5 (w_A + w_B) . n * dt. A zero vector, or one
// along n (nothing left in the plane), becomes zero.
template <class T>
[[gnu::always_inline]] inline void rotate_with_contact(V3<T>& s, const V3<T>& n,
                                                       const T& spin_angle) {
  const T norm2 = squared_norm(s);
  V3<T> turned = s - dot(s, n) * n;
  turned += spin_angle * cross(n, turned);
  const T turned2 = squared_norm(turned);
  const MaskOf<T> in_plane = turned2 > T(0.0);
  const T scale = lane_sqrt(norm2 / select(in_plane, turned2, T(1.0)));
  s = turned * select(in_plane, scale, T(0.0));
}

}  // namespace gransweep
