// The full contact law of docs/physics.md, section 1, composed at compile time from one
// sub-model per axis (contact_models/registry.hpp: normal, tangential, twisting) and the
// effects a scene uses. Rolling, twisting, viscous damping and the per-contact energy
// ledger are template switches: a scene that leaves one out runs an instantiation in
// which that code does not exist.
//
// The law is written once, branch-free, over a number type T (lanes.hpp): T = double
// evaluates one contact, T = DoubleLanes a pack of contacts side by side (the contact
// loop), with the same lines.
//
// Sign conventions: n points from B to A, delta = R_A + R_B - |x_A - x_B| (> 0 in
// contact), v = velocity of A's contact point relative to B's. Work increments use the
// trapezoid rule over the step, 1/2 (F_old + F_new) . (displacement increment), and the
// increments are those of the mid-step geometry (below), so forces and displacements
// are paired at matching times (second order in dt).
#pragma once

#include <cmath>

#include "gransweep/contact_models/registry.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/contact_state.hpp"
#include "gransweep/lanes.hpp"
#include "gransweep/objective_rotation.hpp"
#include "gransweep/spring_with_limit.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

// ledger: the per-mode work and stored energy of every contact (the energy ledger).
// Model: the composition of sub-models (registry.hpp).
template <bool kRolling, bool kTwisting, bool kDamping, bool kLedger = true,
          class kModel = DefaultModel>
struct Effects {
  static constexpr bool rolling = kRolling;
  static constexpr bool twisting = kTwisting;
  static constexpr bool damping = kDamping;
  static constexpr bool ledger = kLedger;
  using Model = kModel;
};

// The parameters with the constants each sub-model derives from them, computed once per
// contact loop instead of once per contact (no division or sqrt of constants inside).
template <class Model>
struct LawOf {
  explicit LawOf(const ContactParams& params)
      : p(params), normal(params), tangential(params), twisting(params) {}
  ContactParams p;
  typename Model::Normal::Constants normal;
  typename Model::Tangential::Constants tangential;
  typename Model::Twisting::Constants twisting;
};
using ContactLaw = LawOf<DefaultModel>;

// The history of contacts (ContactState, GRANSWEEP_CONTACT_HISTORY) in T.
template <class T>
struct StateOf {
  MaskOf<T> touching, sliding;
#define GRANSWEEP_LANE_scalar(name) T name;
#define GRANSWEEP_LANE_vector(name) V3<T> name;
#define GRANSWEEP_LANE_MEMBER(kind, name) GRANSWEEP_LANE_##kind(name)
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_LANE_MEMBER)
#undef GRANSWEEP_LANE_MEMBER
#undef GRANSWEEP_LANE_vector
#undef GRANSWEEP_LANE_scalar
};

// The history from and to its run of kHistoryDoubles values, entry by entry.
template <class T>
[[gnu::always_inline]] inline void take(T& out, const T* run, int& at) {
  out = run[at++];
}
template <class T>
[[gnu::always_inline]] inline void take(V3<T>& out, const T* run, int& at) {
  out = {run[at], run[at + 1], run[at + 2]};
  at += 3;
}
template <class T>
[[gnu::always_inline]] inline void put(const T& in, T* run, int& at) {
  run[at++] = in;
}
template <class T>
[[gnu::always_inline]] inline void put(const V3<T>& in, T* run, int& at) {
  run[at] = in.x, run[at + 1] = in.y, run[at + 2] = in.z;
  at += 3;
}
// Every history entry set to zero in the lanes of `where`.
template <class M, class T>
[[gnu::always_inline]] inline void clear_where(const M& where, T& x) {
  x = select(where, T(0.0), x);
}
template <class M, class T>
[[gnu::always_inline]] inline void clear_where(const M& where, V3<T>& x) {
  x = select(where, V3<T>::zero(), x);
}
template <class M, class T>
[[gnu::always_inline]] inline void clear_history_where(const M& where, StateOf<T>& s) {
#define GRANSWEEP_CLEAR(kind, name) clear_where(where, s.name);
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_CLEAR)
#undef GRANSWEEP_CLEAR
}

template <class T>
[[gnu::always_inline]] inline void history_from_run(StateOf<T>& s, const T* run) {
  int at = 0;
#define GRANSWEEP_TAKE(kind, name) take(s.name, run, at);
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_TAKE)
#undef GRANSWEEP_TAKE
}
template <class T>
[[gnu::always_inline]] inline void history_to_run(const StateOf<T>& s, T* run) {
  int at = 0;
#define GRANSWEEP_PUT(kind, name) put(s.name, run, at);
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_PUT)
#undef GRANSWEEP_PUT
}

// Geometry and kinematics of pairs at the current step.
template <class T>
struct PairOf {
  V3<T> n;       // unit normal, B to A
  T delta;       // overlap (m); <= 0 means apart
  T inv_dist;    // 1 / |x_A - x_B| = 1 / (ra + rb - delta) (1/m)
  T ra, rb;      // radii (m)
  T mstar;       // reduced mass (kg); only read when damping acts
  V3<T> va, vb;  // centre velocities at the half step (m/s)
  V3<T> wa, wb;  // angular velocities at the half step (rad/s)
};

// What the law hands back: loads on both particles and the energy increments of this
// step, from the same lines that computed the forces. Energies are only written when
// the ledger is on.
template <class T>
struct ResultOf {
  V3<T> force_a, torque_a, torque_b;   // force on A (B receives -force_a); torques about centres
  ModesOf<T> work, stored;             // work on the springs this step; spring energy after it
  T damped_normal, damped_tangential;  // energy taken by the viscous dampers this step
  T normal_loading_work;               // normal spring work if delta grew (paper eq. 20)
  T tangential_limit_work;             // the paper's eq. 21, read literally (below)
};

template <class Fx, class T>
[[gnu::always_inline]] inline void contact_law(const LawOf<typename Fx::Model>& law,
                                               const PairOf<T>& in, double dt_value, StateOf<T>& s,
                                               ResultOf<T>& out) {
  using M = MaskOf<T>;
  using Normal = typename Fx::Model::Normal;
  using Tangential = typename Fx::Model::Tangential;
  using Twisting = typename Fx::Model::Twisting;
  const ContactParams& p = law.p;
  const T zero(0.0), half(0.5), dt(dt_value);
  const V3<T>& n = in.n;
  const M in_contact = in.delta > zero;
  // A contact that opens this step: the normal spring's work runs from delta_prev to
  // contact loss (0), and whatever the tangential, rolling and twisting springs still
  // hold is lost from the stored sum with no work done, which the ledger therefore
  // counts as dissipated in its mode.
  const T opening_work = select(s.touching && !in_contact, -half * s.fn_prev * s.delta_prev, zero);
  // A new contact starts on the virgin branch from zero overlap. (Packs where every
  // lane is an old contact, or every lane touches, skip the selects below: one
  // well-predicted branch per pack.)
  const M fresh = !s.touching;
  if (any_lane(fresh)) clear_history_where(fresh, s);

  // Normal spring.
  const T rstar = in.ra * in.rb / (in.ra + in.rb);
  const NormalForce<T> normal = Normal::evaluate(law.normal, in.delta, rstar, s.delta_max);
  const T fn = normal.fn;
  const T d_delta = in.delta - s.delta_prev;
  if constexpr (Fx::ledger) {
    out.work.normal = half * (s.fn_prev + fn) * d_delta;
    out.stored.normal = Normal::stored(law.normal, normal, in.delta);
    // The paper's eq. 20 books every loading increment as dissipated; kept beside the
    // ledger (not in it) so the two accountings can be compared on one run.
    out.normal_loading_work = select(d_delta > zero, out.work.normal, zero);
  }

  // Relative motion of the contact points; branch vectors from centre to contact.
  const T arm_a_len = in.ra - half * in.delta, arm_b_len = in.rb - half * in.delta;
  // w_A x arm_A - w_B x arm_B = -w_arm x n
  const V3<T> w_arm = arm_a_len * in.wa + arm_b_len * in.wb;
  const V3<T> dv = in.va - in.vb;
  const V3<T> v = dv - cross(w_arm, n);
  const T vn = dot(v, n);
  const V3<T> vt = v - vn * n;
  const V3<T> w_sum = in.wa + in.wb;
  const T spin_angle = half * dt * dot(w_sum, n);

  // The spring increments pair half-step velocities with the mid-step geometry, where
  // they belong, carried into the new tangent plane by half of this step's turn (the
  // turn the springs get). Pairing them with the new geometry instead is first order:
  // the spring then takes in increments the applied forces never worked through, and
  // the energy balance drifts linearly in dt wherever normals turn under rotating
  // particles. To first order in dt the mid-step normal is n - (dt/2) n_dot, with the
  // normal's rate n_dot = (v_A - v_B)_t / |x_A - x_B|, and the arms are shorter
  // by (dt/4) v_n: the terms below, which keep the balance second order.
  const T half_dt2 = half * dt * dt;
  const V3<T> n_dot = in.inv_dist * (dv - vn * n);
  const V3<T> turn = half * spin_angle * dt * n;  // cross(turn, x): half the spin, times dt

  // Tangential spring with Coulomb limit.
  rotate_with_contact(s.ft, n, spin_angle);
  const TangentialSpring<T> spring =
      Tangential::spring(law.tangential, in.delta, s.delta_prev, rstar, s.ft);
  const V3<T> ft_old = s.ft;
  const V3<T> arm_turn = cross(w_arm, n_dot);
  const V3<T> slip_increment =
      vt * dt + cross(turn, vt) +
      half_dt2 * (arm_turn - dot(arm_turn, n) * n + vn * (half * cross(w_sum, n) + n_dot));
  const T limit = T(p.mu_p) * fn;
  s.sliding = update_spring_with_limit(s.ft, slip_increment, spring.k, limit);
  if constexpr (Fx::ledger) {
    out.work.tangential = -half * dot(ft_old + s.ft, slip_increment);
    out.stored.tangential = squared_norm(s.ft) * spring.half_inv_k;
    // The paper's eq. 21, kept beside the ledger (not in it). With the elastic limit
    // delta_s^e = f_limit / k_s of this step: a step that starts at or beyond it books
    // f_limit (delta_s^2 - delta_s^1), the increment measured along the spring's stretch
    // -ft_old / |ft_old| (line 1); a step that starts below it and ends at the limit
    // books the trapezoid from delta_s^1 to delta_s^e, (f_limit^2 - |ft_old|^2) / (2 k_s),
    // and nothing for the slip beyond (line 2, read on the steps that cross the limit).
    const T ft_old2 = squared_norm(ft_old);
    const M from_limit = ft_old2 >= limit * limit;
    const T stretch =
        -dot(ft_old, slip_increment) / lane_sqrt(select(ft_old2 > zero, ft_old2, T(1.0)));
    const T crossing = (limit * limit - ft_old2) * spring.half_inv_k;
    out.tangential_limit_work =
        select(from_limit, limit * stretch, select(s.sliding, crossing, zero));
  }

  // Viscous damping where the normal model says (off the virgin branch for Walton–Braun)
  // and while sticking (tangential). The normal damper never pulls the pair together.
  T fdn = zero;
  V3<T> fdt = V3<T>::zero();
  if constexpr (Fx::damping) {
    const T sqrt_mstar = lane_sqrt(in.mstar);
    fdn = select(normal.damped, lane_max(-normal.damper * sqrt_mstar * vn, -fn), zero);
    fdt = select(s.sliding, V3<T>::zero(), (-spring.damper * sqrt_mstar) * vt);
    if constexpr (Fx::ledger) {
      rotate_with_contact(s.fdt, n, spin_angle);
      out.damped_normal = half * (s.fdn_prev + fdn) * d_delta;
      out.damped_tangential = -half * dot(s.fdt + fdt, slip_increment);
    }
  }
  // Without damping (e.g. a phase after one with it) no stale damper force survives in
  // the state that outputs read the contact force from.
  s.fdn_prev = fdn;
  s.fdt = fdt;

  V3<T> moment = V3<T>::zero();
  if constexpr (Fx::rolling || Fx::twisting) {
    const V3<T> w_rel = in.wa - in.wb;
    const MomentKinematics<T> kin{n,  w_rel,    dot(w_rel, n), turn,  n_dot,
                                  dt, half_dt2, spin_angle,    rstar, fn};
    moment = Twisting::template evaluate<Fx>(law.twisting, kin, s, out);
  }

  // Torques: arm_A = -arm_a_len n, arm_B = arm_b_len n.
  const V3<T> f_tangent = s.ft + fdt;
  const V3<T> n_x_ft = cross(n, f_tangent);
  out.force_a = (fn + fdn) * n + f_tangent;
  out.torque_a = moment - arm_a_len * n_x_ft;
  out.torque_b = -arm_b_len * n_x_ft - moment;
  s.delta_prev = in.delta;
  s.fn_prev = fn;

  s.touching = in_contact;
  if constexpr (Fx::ledger) {
    if constexpr (!Fx::rolling) out.work.rolling = out.stored.rolling = zero;
    if constexpr (!Fx::twisting) out.work.twisting = out.stored.twisting = zero;
    if constexpr (!Fx::damping) out.damped_normal = out.damped_tangential = zero;
  }
  if (all_lanes(in_contact)) return;

  // Pairs apart after this step: nothing acts, the history is gone (an apart contact's
  // state is all zero, which the fresh-contact reset above also relies on).
  const V3<T> none = V3<T>::zero();
  out.force_a = select(in_contact, out.force_a, none);
  out.torque_a = select(in_contact, out.torque_a, none);
  out.torque_b = select(in_contact, out.torque_b, none);
  if constexpr (Fx::ledger) {
    out.work.normal = select(in_contact, out.work.normal, opening_work);
    out.work.tangential = select(in_contact, out.work.tangential, zero);
    out.stored.normal = select(in_contact, out.stored.normal, zero);
    out.stored.tangential = select(in_contact, out.stored.tangential, zero);
    out.normal_loading_work = select(in_contact, out.normal_loading_work, zero);
    out.tangential_limit_work = select(in_contact, out.tangential_limit_work, zero);
    if constexpr (Fx::rolling) {
      out.work.rolling = select(in_contact, out.work.rolling, zero);
      out.stored.rolling = select(in_contact, out.stored.rolling, zero);
    }
    if constexpr (Fx::twisting) {
      out.work.twisting = select(in_contact, out.work.twisting, zero);
      out.stored.twisting = select(in_contact, out.stored.twisting, zero);
    }
    if constexpr (Fx::damping) {
      out.damped_normal = select(in_contact, out.damped_normal, zero);
      out.damped_tangential = select(in_contact, out.damped_tangential, zero);
    }
  }
  s.sliding = s.sliding && in_contact;
  clear_history_where(!in_contact, s);
}

// One pair, in the kernel's Eigen types (tests, tools).
struct PairInput {
  Vec3 n;         // unit normal, B to A
  double delta;   // overlap (m); <= 0 means apart
  double ra, rb;  // radii (m)
  double mstar;   // reduced mass (kg); only read when damping acts
  Vec3 va, vb;    // centre velocities at the half step (m/s)
  Vec3 wa, wb;    // angular velocities at the half step (rad/s)
};

inline V3<double> to_v3(const Vec3& v) {
  return {v[0], v[1], v[2]};
}
inline Vec3 to_vec3(const V3<double>& v) {
  return {v.x, v.y, v.z};
}

inline StateOf<double> to_lanes(const ContactState& s) {
  StateOf<double> out;
  out.touching = s.touching;
  out.sliding = s.sliding;
  history_from_run(out, s.history());
  return out;
}
inline ContactState from_lanes(const StateOf<double>& s) {
  ContactState out;
  out.touching = s.touching;
  out.sliding = s.sliding;
  history_to_run(s, out.history());
  return out;
}

// One contact at a time, in the kernel's types: the same law with T = double.
template <class Fx>
inline void evaluate_contact(const LawOf<typename Fx::Model>& law, const PairInput& in, double dt,
                             ContactState& s, ContactResult& out) {
  const PairOf<double> pair{to_v3(in.n),  in.delta,     1.0 / (in.ra + in.rb - in.delta),
                            in.ra,        in.rb,        in.mstar,
                            to_v3(in.va), to_v3(in.vb), to_v3(in.wa),
                            to_v3(in.wb)};
  StateOf<double> state = to_lanes(s);
  ResultOf<double> r{};
  contact_law<Fx>(law, pair, dt, state, r);
  s = from_lanes(state);
  out.force_a = to_vec3(r.force_a);
  out.torque_a = to_vec3(r.torque_a);
  out.torque_b = to_vec3(r.torque_b);
  out.work = r.work;
  out.stored = r.stored;
  out.damped_normal = r.damped_normal;
  out.damped_tangential = r.damped_tangential;
  out.normal_loading_work = r.normal_loading_work;
  out.tangential_limit_work = r.tangential_limit_work;
}

template <class Fx>
inline void evaluate_contact(const ContactParams& p, const PairInput& in, double dt,
                             ContactState& s, ContactResult& out) {
  evaluate_contact<Fx>(LawOf<typename Fx::Model>(p), in, dt, s, out);
}

}  // namespace gransweep
