// Walton–Braun hysteretic normal spring (paper eq. 13; DESIGN section 4).
//
//   virgin loading (delta >= delta_max):  f_n = K_n delta,           delta_max := delta
//   unload / reload (delta < delta_max):  f_n = max(0, K_n delta_max - K_u (delta_max - delta))
//
// with K_u = E_r K_n. The energy the spring gives back on unloading is f_n^2 / (2 K_u)
// on both branches, so that is the stored energy; the rest of the loading work is
// dissipated. Head-on without viscous damping: restitution sqrt(1/E_r).
// Units: N/m, m, N.
#pragma once

#include <algorithm>

namespace gransweep {

struct NormalWaltonBraun {
  // Normal force for overlap delta > 0; raises delta_max on the virgin branch.
  static double force(double kn, double ku, double delta, double& delta_max) {
    if (delta >= delta_max) {
      delta_max = delta;
      return kn * delta;
    }
    return std::max(0.0, kn * delta_max - ku * (delta_max - delta));
  }

  static double stored(double fn, double ku) { return fn * fn / (2.0 * ku); }
};

}  // namespace gransweep
