// Hertz elastic normal spring (docs/physics.md, section 1.2).
//
//   f_n = 4/3 E* sqrt(R*) delta^(3/2),   E* = E / (2 (1 - nu^2))  (two spheres of one material)
//
// Elastic: the stored energy is the whole loading work, 8/15 E* sqrt(R*) delta^(5/2)
// = 2/5 f_n delta, and without damping a head-on impact has restitution 1. The viscous
// damper acts on loading and unloading with the tangent stiffness k_n = 2 E* a,
// a = sqrt(R* delta), so c_n = 2 beta sqrt(m* k_n) grows as delta^(1/4) (Tsuji et al.
// 1992): the restitution then depends on beta only, not on the impact speed. It never
// pulls the pair together. Units: Pa, m, N.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include "gransweep/contact_model_table.hpp"
#include "gransweep/contact_models/normal_force.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/lanes.hpp"

namespace gransweep {

struct NormalHertz {
  // Its name and the keys of "contact" it reads: entry 1 of kNormalModelTable
  // (contact_model_table.hpp), whose order registry.hpp checks.
  static constexpr const ModelDeclaration& declaration = kNormalModelTable.models[1];
  static constexpr std::string_view name = declaration.name;

  struct Constants {
    explicit Constants(const ContactParams& p)
        : four_thirds_e_star(4.0 / 3.0 * p.e_star()),
          two_e_star(2.0 * p.e_star()),
          two_beta(2.0 * p.damping) {}
    double four_thirds_e_star, two_e_star, two_beta;
  };

  // The tangent stiffness 2 E* sqrt(R* delta) at overlap delta between spheres of reduced
  // radius rstar (N/m).
  static double stiffness(const ContactParams& p, double rstar, double delta) {
    return 2.0 * p.e_star() * std::sqrt(rstar * delta);
  }
  static constexpr std::string_view stiffness_field = "youngs_modulus";
  // The time step: the stiffness at the largest overlap a run accepts (numerics.max_overlap
  // of the smallest radius; a larger one stops the run), between the smallest sphere and a
  // flat (R* = r_min), so dt is stable at every overlap the run can reach.
  static double stable_stiffness(const ContactParams& p, double r_min, double max_overlap) {
    return stiffness(p, r_min, max_overlap * r_min);
  }
  // The servo: the tangent stiffness at the overlap that carries `force`.
  static double servo_stiffness(const ContactParams& p, double rstar, double force) {
    const double delta = std::cbrt(std::pow(0.75 * force / (p.e_star() * std::sqrt(rstar)), 2));
    return stiffness(p, rstar, delta);
  }

  template <class T>
  [[gnu::always_inline]] static NormalForce<T> evaluate(const Constants& c, const T& delta,
                                                        const T& rstar, T& /*delta_max*/) {
    const T d = lane_max(delta, T(0.0));
    const T a = lane_sqrt(rstar * d);  // contact radius
    NormalForce<T> out;
    out.fn = T(c.four_thirds_e_star) * a * d;
    out.damper = T(c.two_beta) * lane_sqrt(T(c.two_e_star) * a);
    out.damped = d > T(0.0);
    return out;
  }

  template <class T>
  [[gnu::always_inline]] static T stored(const Constants&, const NormalForce<T>& f,
                                         const T& delta) {
    return T(0.4) * f.fn * lane_max(delta, T(0.0));
  }
};

}  // namespace gransweep
