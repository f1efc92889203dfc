// What a normal sub-model hands the contact law (docs/physics.md, section 1): the spring
// force, and where and how stiffly the viscous damper acts.
#pragma once

#include "gransweep/lanes.hpp"

namespace gransweep {

template <class T>
struct NormalForce {
  T fn;              // spring normal force (N), >= 0
  T damper;          // 2 beta sqrt(k) of the damper's stiffness k; times sqrt(m*) (kg/s)
  MaskOf<T> damped;  // where the normal damper acts
};

// What a tangential sub-model hands the law for this step: the spring's stiffness, its
// inverse for the stored energy, and the damper's 2 beta sqrt(k).
template <class T>
struct TangentialSpring {
  T k;           // N/m
  T half_inv_k;  // 1 / (2 k), 0 where k is 0
  T damper;      // 2 beta sqrt(k) (sqrt(N/m))
};

}  // namespace gransweep
