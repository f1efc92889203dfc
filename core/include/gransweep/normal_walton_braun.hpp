// Walton–Braun hysteretic normal spring (paper eq. 13; docs/physics.md, section 1).
//
//   virgin loading (delta >= delta_max):  f_n = K_n delta,           delta_max := delta
//   unload / reload (delta < delta_max):  f_n = max(0, K_n delta_max - K_u (delta_max - delta))
//
// with K_u = E_r K_n. The energy the spring gives back on unloading is f_n^2 / (2 K_u)
// on both branches, so that is the stored energy; the rest of the loading work is
// dissipated. Head-on without viscous damping: restitution sqrt(1/E_r).
// Units: N/m, m, N.
#pragma once

#include "gransweep/lanes.hpp"

namespace gransweep {

struct NormalWaltonBraun {
  // Normal force for overlap delta > 0; raises delta_max on the virgin branch.
  template <class T>
  [[gnu::always_inline]] static T force(const T& kn, const T& ku, const T& delta, T& delta_max) {
    const MaskOf<T> virgin = delta >= delta_max;
    const T reloaded = lane_max(T(0.0), kn * delta_max - ku * (delta_max - delta));
    delta_max = select(virgin, delta, delta_max);
    return select(virgin, kn * delta, reloaded);
  }
};

}  // namespace gransweep
