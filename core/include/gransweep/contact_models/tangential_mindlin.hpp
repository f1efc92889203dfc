// Mindlin tangential spring with the Coulomb limit (docs/physics.md, section 1.4):
//
//   k_t = 8 G* a,  a = sqrt(R* delta),  G* = G / (2 (2 - nu)) = E / (4 (2 - nu)(1 + nu))
//
// (two spheres of one material), used incrementally, F_t -= k_t increment, capped at
// mu_p f_n. Load history as LAMMPS `mindlin_rescale`: while the contact radius shrinks the
// spring force is scaled by a_new / a_old before the increment, so that an unloading contact
// does not keep a force its softer spring could not have built (without it, the stored
// energy |F_t|^2 / (2 k_t) would grow with no work done: energy from nothing). A growing
// radius leaves F_t as it is. The damper acts while sticking, c_t = 2 beta sqrt(m* k_t).
// Units: Pa, m, N/m.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include "gransweep/contact_model_table.hpp"
#include "gransweep/contact_models/normal_force.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/lanes.hpp"

namespace gransweep {

struct TangentialMindlin {
  // Its name and the keys of "contact" it reads: entry 1 of kTangentialModelTable
  // (contact_model_table.hpp), whose order registry.hpp checks.
  static constexpr const ModelDeclaration& declaration = kTangentialModelTable.models[1];
  static constexpr std::string_view name = declaration.name;
  static constexpr std::string_view stiffness_field = "youngs_modulus";

  struct Constants {
    explicit Constants(const ContactParams& p)
        : eight_g_star(8.0 * p.g_star()), two_beta(2.0 * p.damping) {}
    double eight_g_star, two_beta;
  };

  // The stiffness follows from E and nu, so only the limit decides.
  static bool acts(const ContactParams& p) { return p.mu_p > 0; }

  // The stiffness 8 G* sqrt(R* delta) at overlap delta (N/m).
  static double stiffness(const ContactParams& p, double rstar, double delta) {
    return 8.0 * p.g_star() * std::sqrt(rstar * delta);
  }
  // At the largest overlap a run accepts, as NormalHertz::stable_stiffness.
  static double stable_stiffness(const ContactParams& p, double r_min, double max_overlap) {
    return stiffness(p, r_min, max_overlap * r_min);
  }

  template <class T>
  [[gnu::always_inline]] static TangentialSpring<T> spring(const Constants& c, const T& delta,
                                                           const T& delta_prev, const T& rstar,
                                                           V3<T>& ft) {
    const T zero(0.0);
    const T a = lane_sqrt(rstar * lane_max(delta, zero));
    const T a_prev = lane_sqrt(rstar * lane_max(delta_prev, zero));
    const MaskOf<T> shrinks = a < a_prev;
    ft = select(shrinks, ft * (a / select(shrinks, a_prev, T(1.0))), ft);
    const T k = T(c.eight_g_star) * a;
    const T half_inv_k = select(k > zero, T(0.5) / select(k > zero, k, T(1.0)), zero);
    return {k, half_inv_k, T(c.two_beta) * lane_sqrt(k)};
  }
};

}  // namespace gransweep
