// Walton–Braun hysteretic normal spring (paper eq. 13; docs/physics.md, section 1.1).
//
//   virgin loading (delta >= delta_max):  f_n = K_n delta,           delta_max := delta
//   unload / reload (delta < delta_max):  f_n = max(0, K_n delta_max - K_u (delta_max - delta))
//
// with K_u = E_r K_n. The energy the spring gives back on unloading is f_n^2 / (2 K_u)
// on both branches, so that is the stored energy; the rest of the loading work is
// dissipated. Head-on without viscous damping: restitution sqrt(1/E_r). The viscous
// damper acts only off the virgin branch, with the unload stiffness K_u.
// Units: N/m, m, N.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include "gransweep/contact_model_table.hpp"
#include "gransweep/contact_models/normal_force.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/lanes.hpp"

namespace gransweep {

struct NormalWaltonBraun {
  // Its name and the keys of "contact" it reads: entry 0 of kNormalModelTable
  // (contact_model_table.hpp), whose order registry.hpp checks.
  static constexpr const ModelDeclaration& declaration = kNormalModelTable.models[0];
  static constexpr std::string_view name = declaration.name;

  struct Constants {
    explicit Constants(const ContactParams& p)
        : kn(p.kn), ku(p.ku()), half_inv_ku(0.5 / ku), damper(2.0 * p.damping * std::sqrt(ku)) {}
    double kn, ku;
    double half_inv_ku;  // 1 / (2 K_u): the spring energy
    double damper;       // 2 beta sqrt(K_u): times sqrt(m*), the damper coefficient
  };

  // The field that sets the stiffness, and the stiffnesses the time step and the servo
  // are scaled by: the unload slope K_u (the steepest), and the loading slope K_n.
  static constexpr std::string_view stiffness_field = "kn";
  static double stable_stiffness(const ContactParams& p, double /*r_min*/, double /*overlap*/) {
    return p.ku();
  }
  static double servo_stiffness(const ContactParams& p, double /*rstar*/, double /*force*/) {
    return p.kn;
  }

  // Normal force for overlap delta > 0; raises delta_max on the virgin branch.
  template <class T>
  [[gnu::always_inline]] static T force(const T& kn, const T& ku, const T& delta, T& delta_max) {
    const MaskOf<T> virgin = delta >= delta_max;
    const T reloaded = lane_max(T(0.0), kn * delta_max - ku * (delta_max - delta));
    delta_max = select(virgin, delta, delta_max);
    return select(virgin, kn * delta, reloaded);
  }

  template <class T>
  [[gnu::always_inline]] static NormalForce<T> evaluate(const Constants& c, const T& delta,
                                                        const T& /*rstar*/, T& delta_max) {
    NormalForce<T> out;
    out.fn = force(T(c.kn), T(c.ku), delta, delta_max);
    out.damped = delta < delta_max;
    out.damper = T(c.damper);
    return out;
  }

  template <class T>
  [[gnu::always_inline]] static T stored(const Constants& c, const NormalForce<T>& f,
                                         const T& /*delta*/) {
    return f.fn * f.fn * T(c.half_inv_ku);
  }
};

}  // namespace gransweep
