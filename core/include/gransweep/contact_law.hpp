// The full contact law of DESIGN section 4, composed at compile time from the effects
// a scene uses. Rolling, twisting and viscous damping are template switches: a scene
// that leaves one out runs an instantiation in which that code does not exist.
//
// Sign conventions: n points from B to A, delta = R_A + R_B - |x_A - x_B| (> 0 in
// contact), v = velocity of A's contact point relative to B's. Work increments use the
// trapezoid rule over the step, 1/2 (F_old + F_new) . (displacement increment), so
// forces and displacements are paired at matching times (second order in dt).
#pragma once

#include <algorithm>
#include <cmath>

#include "gransweep/contact_params.hpp"
#include "gransweep/contact_state.hpp"
#include "gransweep/normal_walton_braun.hpp"
#include "gransweep/objective_rotation.hpp"
#include "gransweep/spring_with_limit.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

template <bool kRolling, bool kTwisting, bool kDamping>
struct Effects {
  static constexpr bool rolling = kRolling;
  static constexpr bool twisting = kTwisting;
  static constexpr bool damping = kDamping;
};

// Geometry and kinematics of one pair at the current step.
struct PairInput {
  Vec3 n;         // unit normal, B to A
  double delta;   // overlap (m); <= 0 means apart
  double ra, rb;  // radii (m)
  double mstar;   // reduced mass (kg)
  Vec3 va, vb;    // centre velocities at the half step (m/s)
  Vec3 wa, wb;    // angular velocities at the half step (rad/s)
};

// Books the step in which a touching contact opens. The springs let go: the normal
// spring's work runs from delta_prev to contact loss (0), and whatever the tangential,
// rolling and twisting springs still hold is lost from the stored sum with no work
// done, which the ledger therefore counts as dissipated in its mode.
inline void open_contact(ContactState& s, ContactResult& out) {
  out.work.normal = -0.5 * s.fn_prev * s.delta_prev;
  s = ContactState{};
}

template <class Fx>
inline void evaluate_contact(const ContactParams& p, const PairInput& in, double dt,
                             ContactState& s, ContactResult& out) {
  out = ContactResult{};
  out.overlap = in.delta;
  if (in.delta <= 0) {
    if (s.touching) open_contact(s, out);
    return;
  }
  if (!s.touching) {  // a new contact starts on the virgin branch from zero overlap
    s = ContactState{};
    s.touching = true;
  }
  const Vec3& n = in.n;
  const double ku = p.ku();

  // Normal spring.
  const double fn = NormalWaltonBraun::force(p.kn, ku, in.delta, s.delta_max);
  const double d_delta = in.delta - s.delta_prev;
  out.work.normal = 0.5 * (s.fn_prev + fn) * d_delta;
  out.stored.normal = NormalWaltonBraun::stored(fn, ku);
  const bool off_virgin = in.delta < s.delta_max;

  // Relative motion of the contact points; branch vectors from centre to contact.
  const Vec3 arm_a = -(in.ra - 0.5 * in.delta) * n;
  const Vec3 arm_b = (in.rb - 0.5 * in.delta) * n;
  const Vec3 v = (in.va + in.wa.cross(arm_a)) - (in.vb + in.wb.cross(arm_b));
  const double vn = v.dot(n);
  const Vec3 vt = v - vn * n;
  const double spin_angle = 0.5 * (in.wa + in.wb).dot(n) * dt;

  // Tangential spring with Coulomb limit.
  rotate_with_contact(s.ft, n, spin_angle);
  const Vec3 ft_old = s.ft;
  const Vec3 slip_increment = vt * dt;
  out.sliding = update_spring_with_limit(s.ft, slip_increment, p.ks, p.mu_p * fn);
  out.work.tangential = -0.5 * (ft_old + s.ft).dot(slip_increment);
  out.stored.tangential = spring_energy(s.ft, p.ks);

  // Viscous damping, only on the unload/reload branch (normal) and while sticking
  // (tangential). The normal damper never pulls the pair together.
  double fdn = 0;
  Vec3 fdt = Vec3::Zero();
  if constexpr (Fx::damping) {
    if (off_virgin) {
      const double cn = 2.0 * p.damping * std::sqrt(in.mstar * ku);
      fdn = std::max(-cn * vn, -fn);
    }
    rotate_with_contact(s.fdt, n, spin_angle);
    if (!out.sliding) fdt = -2.0 * p.damping * std::sqrt(in.mstar * p.ks) * vt;
    out.damped_normal = 0.5 * (s.fdn_prev + fdn) * d_delta;
    out.damped_tangential = -0.5 * (s.fdt + fdt).dot(slip_increment);
    s.fdn_prev = fdn;
    s.fdt = fdt;
  }

  const double rstar = in.ra * in.rb / (in.ra + in.rb);
  const Vec3 w_rel = in.wa - in.wb;
  const double w_twist = w_rel.dot(n);
  Vec3 moment = Vec3::Zero();

  // Rolling resistance: spring on the relative rotation in the tangent plane.
  if constexpr (Fx::rolling) {
    rotate_with_contact(s.mr, n, spin_angle);
    const Vec3 mr_old = s.mr;
    const Vec3 roll_increment = (w_rel - w_twist * n) * dt;
    update_spring_with_limit(s.mr, roll_increment, p.kr, p.mu_r * rstar * fn);
    out.work.rolling = -0.5 * (mr_old + s.mr).dot(roll_increment);
    out.stored.rolling = spring_energy(s.mr, p.kr);
    moment += s.mr;
  }

  // Twisting resistance: spring on the relative rotation about n.
  if constexpr (Fx::twisting) {
    const double mtw_old = s.mtw;
    const double twist_increment = w_twist * dt;
    update_spring_with_limit(s.mtw, twist_increment, p.ktw, p.mu_tw * rstar * fn);
    out.work.twisting = -0.5 * (mtw_old + s.mtw) * twist_increment;
    out.stored.twisting = spring_energy(s.mtw, p.ktw);
    moment += s.mtw * n;
  }

  const Vec3 f_tangent = s.ft + fdt;
  out.force_a = (fn + fdn) * n + f_tangent;
  out.torque_a = arm_a.cross(f_tangent) + moment;
  out.torque_b = -arm_b.cross(f_tangent) - moment;

  s.delta_prev = in.delta;
  s.fn_prev = fn;
}

}  // namespace gransweep
