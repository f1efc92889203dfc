// Linear tangential spring with the Coulomb limit (paper eq. 14; docs/physics.md, section
// 1.3): F_t -= K_s increment, capped at mu_p f_n (spring_with_limit.hpp). Stored energy
// |F_t|^2 / (2 K_s); the viscous damper acts while sticking with c_t = 2 beta sqrt(m* K_s).
// Units: N/m.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include "gransweep/contact_model_table.hpp"
#include "gransweep/contact_models/normal_force.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/lanes.hpp"

namespace gransweep {

struct TangentialLinear {
  // Its name and the keys of "contact" it reads: entry 0 of kTangentialModelTable
  // (contact_model_table.hpp), whose order registry.hpp checks.
  static constexpr const ModelDeclaration& declaration = kTangentialModelTable.models[0];
  static constexpr std::string_view name = declaration.name;
  static constexpr std::string_view stiffness_field = "ks";

  struct Constants {
    explicit Constants(const ContactParams& p)
        : ks(p.ks),
          half_inv_ks(p.ks > 0 ? 0.5 / p.ks : 0.0),
          damper(2.0 * p.damping * std::sqrt(p.ks)) {}
    double ks, half_inv_ks, damper;
  };

  // The spring can hold a load: it has a stiffness and a limit.
  static bool acts(const ContactParams& p) { return p.ks > 0 && p.mu_p > 0; }

  static double stable_stiffness(const ContactParams& p, double /*r_min*/, double /*overlap*/) {
    return p.ks;
  }

  // This step's spring. (A linear spring keeps its force as the overlap changes.)
  template <class T>
  [[gnu::always_inline]] static TangentialSpring<T> spring(const Constants& c, const T& /*delta*/,
                                                           const T& /*delta_prev*/,
                                                           const T& /*rstar*/, V3<T>& /*ft*/) {
    return {T(c.ks), T(c.half_inv_ks), T(c.damper)};
  }
};

}  // namespace gransweep
