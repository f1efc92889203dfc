// The full contact law of DESIGN section 4, composed at compile time from the effects
// a scene uses. Rolling, twisting, viscous damping and the per-contact energy ledger are
// template switches: a scene that leaves one out runs an instantiation in which that
// code does not exist.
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

// ledger: the per-mode work and stored energy of every contact (the energy ledger).
template <bool kRolling, bool kTwisting, bool kDamping, bool kLedger = true>
struct Effects {
  static constexpr bool rolling = kRolling;
  static constexpr bool twisting = kTwisting;
  static constexpr bool damping = kDamping;
  static constexpr bool ledger = kLedger;
};

// The parameters with the constants the law derives from them, computed once per
// contact loop instead of once per contact (no division or sqrt of constants inside).
struct ContactLaw {
  explicit ContactLaw(const ContactParams& params)
      : p(params),
        ku(params.ku()),
        half_inv_ku(0.5 / ku),
        half_inv_ks(params.ks > 0 ? 0.5 / params.ks : 0.0),
        half_inv_kr(params.kr > 0 ? 0.5 / params.kr : 0.0),
        half_inv_ktw(params.ktw > 0 ? 0.5 / params.ktw : 0.0),
        damping_n(2.0 * params.damping * std::sqrt(ku)),
        damping_t(2.0 * params.damping * std::sqrt(params.ks)) {}
  ContactParams p;
  double ku;
  double half_inv_ku, half_inv_ks, half_inv_kr, half_inv_ktw;  // 1 / (2 k): spring energy
  double damping_n, damping_t;  // 2 beta sqrt(K): times sqrt(m*), the damper coefficient
};

// Geometry and kinematics of one pair at the current step.
struct PairInput {
  Vec3 n;         // unit normal, B to A
  double delta;   // overlap (m); <= 0 means apart
  double ra, rb;  // radii (m)
  double mstar;   // reduced mass (kg); only read when damping acts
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

// out must arrive zeroed (ContactResult{}); only what this contact changes is written.
template <class Fx>
[[gnu::always_inline]] inline void evaluate_contact(const ContactLaw& law, const PairInput& in,
                                                    double dt, ContactState& s,
                                                    ContactResult& out) {
  if (in.delta <= 0) {
    if (s.touching) open_contact(s, out);
    return;
  }
  if (!s.touching) {  // a new contact starts on the virgin branch from zero overlap
    s = ContactState{};
    s.touching = true;
  }
  const ContactParams& p = law.p;
  const Vec3& n = in.n;

  // Normal spring.
  const double fn = NormalWaltonBraun::force(p.kn, law.ku, in.delta, s.delta_max);
  const double d_delta = in.delta - s.delta_prev;
  if constexpr (Fx::ledger) {
    out.work.normal = 0.5 * (s.fn_prev + fn) * d_delta;
    out.stored.normal = fn * fn * law.half_inv_ku;
    // The paper's eq. 20 books every loading increment as dissipated; kept beside the
    // ledger (not in it) so the two accountings can be compared on one run.
    if (d_delta > 0) out.normal_loading_work = out.work.normal;
  }
  const bool off_virgin = in.delta < s.delta_max;

  // Relative motion of the contact points; branch vectors from centre to contact.
  const double arm_a_len = in.ra - 0.5 * in.delta, arm_b_len = in.rb - 0.5 * in.delta;
  const Vec3 w_arm =
      arm_a_len * in.wa + arm_b_len * in.wb;  // w_A x arm_A - w_B x arm_B = -w_arm x n
  const Vec3 v = (in.va - in.vb) - w_arm.cross(n);
  const double vn = v.dot(n);
  const Vec3 vt = v - vn * n;
  const double spin_angle = 0.5 * dt * (in.wa + in.wb).dot(n);

  // Tangential spring with Coulomb limit.
  rotate_with_contact(s.ft, n, spin_angle);
  const Vec3 ft_old = s.ft;
  const Vec3 slip_increment = vt * dt;
  s.sliding = update_spring_with_limit(s.ft, slip_increment, p.ks, p.mu_p * fn);
  if constexpr (Fx::ledger) {
    out.work.tangential = -0.5 * (ft_old + s.ft).dot(slip_increment);
    out.stored.tangential = s.ft.squaredNorm() * law.half_inv_ks;
  }

  // Viscous damping, only on the unload/reload branch (normal) and while sticking
  // (tangential). The normal damper never pulls the pair together.
  double fdn = 0;
  Vec3 fdt = Vec3::Zero();
  if constexpr (Fx::damping) {
    const double sqrt_mstar = (off_virgin || !s.sliding) ? std::sqrt(in.mstar) : 0.0;
    if (off_virgin) fdn = std::max(-law.damping_n * sqrt_mstar * vn, -fn);
    rotate_with_contact(s.fdt, n, spin_angle);
    if (!s.sliding) fdt = (-law.damping_t * sqrt_mstar) * vt;
    if constexpr (Fx::ledger) {
      out.damped_normal = 0.5 * (s.fdn_prev + fdn) * d_delta;
      out.damped_tangential = -0.5 * (s.fdt + fdt).dot(slip_increment);
    }
    s.fdn_prev = fdn;
    s.fdt = fdt;
  } else {
    // A phase without damping after one with it (preparation): no stale damper force
    // may survive in the state that outputs read the contact force from.
    s.fdn_prev = 0;
    s.fdt.setZero();
  }

  Vec3 moment = Vec3::Zero();
  if constexpr (Fx::rolling || Fx::twisting) {
    const double rstar = in.ra * in.rb / (in.ra + in.rb);
    const Vec3 w_rel = in.wa - in.wb;
    const double w_twist = w_rel.dot(n);

    // Rolling resistance: spring on the relative rotation in the tangent plane.
    if constexpr (Fx::rolling) {
      rotate_with_contact(s.mr, n, spin_angle);
      const Vec3 mr_old = s.mr;
      const Vec3 roll_increment = (w_rel - w_twist * n) * dt;
      update_spring_with_limit(s.mr, roll_increment, p.kr, p.mu_r * rstar * fn);
      if constexpr (Fx::ledger) {
        out.work.rolling = -0.5 * (mr_old + s.mr).dot(roll_increment);
        out.stored.rolling = s.mr.squaredNorm() * law.half_inv_kr;
      }
      moment += s.mr;
    }

    // Twisting resistance: spring on the relative rotation about n.
    if constexpr (Fx::twisting) {
      const double mtw_old = s.mtw;
      const double twist_increment = w_twist * dt;
      update_spring_with_limit(s.mtw, twist_increment, p.ktw, p.mu_tw * rstar * fn);
      if constexpr (Fx::ledger) {
        out.work.twisting = -0.5 * (mtw_old + s.mtw) * twist_increment;
        out.stored.twisting = s.mtw * s.mtw * law.half_inv_ktw;
      }
      moment += s.mtw * n;
    }
  }

  // Torques: arm_A = -arm_a_len n, arm_B = arm_b_len n.
  const Vec3 f_tangent = s.ft + fdt;
  const Vec3 n_x_ft = n.cross(f_tangent);
  out.force_a = (fn + fdn) * n + f_tangent;
  out.torque_a = moment - arm_a_len * n_x_ft;
  out.torque_b = -arm_b_len * n_x_ft - moment;

  s.delta_prev = in.delta;
  s.fn_prev = fn;
}

// For callers that evaluate one contact at a time (tests, tools).
template <class Fx>
inline void evaluate_contact(const ContactParams& p, const PairInput& in, double dt,
                             ContactState& s, ContactResult& out) {
  evaluate_contact<Fx>(ContactLaw(p), in, dt, s, out);
}

}  // namespace gransweep
