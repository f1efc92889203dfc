// What the rolling and twisting sub-models read of a contact this step
// (docs/physics.md, sections 1.5 and 3): relative rotation rates, the mid-step terms of
// the increments, the lever arm and the normal force that sets the cap.
#pragma once

#include "gransweep/lanes.hpp"

namespace gransweep {

template <class T>
struct MomentKinematics {
  V3<T> n;         // unit normal, B to A
  V3<T> w_rel;     // w_A - w_B (rad/s)
  T w_twist;       // (w_A - w_B) . n
  V3<T> turn;      // half the spin about n, times dt: cross(turn, x) carries x to mid-step
  V3<T> n_dot;     // rate of the normal (1/s)
  T dt, half_dt2;  // dt and dt^2 / 2 (s, s^2)
  T spin_angle;    // 0.5 (w_A + w_B) . n dt: the springs' turn with the contact
  T rstar;         // reduced radius R* = r_A r_B / (r_A + r_B), the lever arm (m)
  T fn;            // spring normal force (N)
};

// The rolling increment in the tangent plane and the twisting increment about n, at the
// mid-step geometry (second order, docs/physics.md, section 3).
template <class T>
[[gnu::always_inline]] inline V3<T> rolling_increment(const MomentKinematics<T>& k) {
  const V3<T> w_roll = k.w_rel - k.w_twist * k.n;
  return w_roll * k.dt + cross(k.turn, w_roll) + k.half_dt2 * k.w_twist * k.n_dot;
}
template <class T>
[[gnu::always_inline]] inline T twisting_increment(const MomentKinematics<T>& k) {
  return k.w_twist * k.dt - k.half_dt2 * dot(k.w_rel, k.n_dot);
}

}  // namespace gransweep
