// The contact law driven by prescribed kinematics: sliding, rolling and twisting work
// against their limits, a normal load/unload cycle, and objectivity under rigid rotation.
#include <gtest/gtest.h>

#include <cmath>

#include "gransweep/contact_law.hpp"

namespace gransweep {
namespace {

using AllOn = Effects<true, true, false>;

struct Driver {
  ContactParams p;
  ContactState s;
  ModeEnergies work, stored;
  double dt = 1e-7;

  ContactResult step(const PairInput& in) {
    ContactResult out;
    evaluate_contact<AllOn>(p, in, dt, s, out);
    work += out.work;
    stored = out.stored;
    return out;
  }
  ModeEnergies dissipated() const { return work - stored; }  // nothing stored at the start
};

PairInput pair_at(double delta) {
  PairInput in;
  in.n = Vec3(0, 0, 1);
  in.delta = delta;
  in.ra = in.rb = 100e-6;
  in.mstar = 5e-9;
  in.va = in.vb = in.wa = in.wb = Vec3::Zero();
  return in;
}

// Drive one mode at constant rate forth and back; the spring first loads elastically to
// its limit L (stiffness k), slides, reverses through 2 L / k of elastic travel, slides
// again. Exact dissipation: L * (total travel - elastic travel) = L * (2 d - 3 L / k).
double expected_forth_and_back(double limit, double k, double one_way) {
  return limit * (2 * one_way - 3 * limit / k);
}

TEST(ContactLaw, SlidingDissipatesCoulombLimitTimesSlipDistance) {
  Driver d;
  d.p.mu_r = d.p.mu_tw = 0;
  const double delta = 1e-6, fn = d.p.kn * delta;
  PairInput in = pair_at(delta);
  const int steps = 20000;
  const double speed = 0.01, one_way = steps * speed * d.dt;
  in.va = Vec3(speed, 0, 0);
  for (int i = 0; i < steps; ++i) d.step(in);
  in.va = Vec3(-speed, 0, 0);
  for (int i = 0; i < steps; ++i) d.step(in);
  const double expected = expected_forth_and_back(d.p.mu_p * fn, d.p.ks, one_way);
  EXPECT_NEAR(d.dissipated().tangential, expected, 2e-4 * expected);
  EXPECT_NEAR(d.s.ft.norm(), d.p.mu_p * fn, 1e-12 * fn);
  EXPECT_NEAR(d.dissipated().normal, 0.5 * fn * delta * (1 - 1 / d.p.er), 1e-9 * fn * delta);
}

TEST(ContactLaw, RollingSaturatesAndDissipatesLimitTimesRotation) {
  Driver d;
  d.p.mu_p = d.p.mu_tw = 0;  // isolate the rolling spring
  const double delta = 1e-6, fn = d.p.kn * delta, rstar = 50e-6;
  PairInput in = pair_at(delta);
  const int steps = 20000;
  const double rate = 20.0, one_way = steps * rate * d.dt;  // rad
  in.wa = Vec3(0, rate, 0);
  for (int i = 0; i < steps; ++i) d.step(in);
  const double limit = d.p.mu_r * rstar * fn;
  EXPECT_NEAR(d.s.mr.norm(), limit, 1e-12 * limit);
  in.wa = Vec3(0, -rate, 0);
  for (int i = 0; i < steps; ++i) d.step(in);
  const double expected = expected_forth_and_back(limit, d.p.kr, one_way);
  EXPECT_NEAR(d.dissipated().rolling, expected, 2e-4 * expected);
  EXPECT_EQ(d.dissipated().twisting, 0.0);
  EXPECT_EQ(d.dissipated().tangential, 0.0);
}

TEST(ContactLaw, TwistingSaturatesAndDissipatesLimitTimesRotation) {
  Driver d;
  d.p.mu_p = 0;
  d.p.mu_r = 0;
  d.p.mu_tw = 0.3;
  const double delta = 1e-6, fn = d.p.kn * delta, rstar = 50e-6;
  PairInput in = pair_at(delta);
  const int steps = 20000;
  const double rate = 20.0, one_way = steps * rate * d.dt;
  in.wa = Vec3(0, 0, rate);
  for (int i = 0; i < steps; ++i) d.step(in);
  in.wa = Vec3(0, 0, -rate);
  for (int i = 0; i < steps; ++i) d.step(in);
  const double limit = d.p.mu_tw * rstar * fn;
  const double expected = expected_forth_and_back(limit, d.p.ktw, one_way);
  EXPECT_NEAR(d.dissipated().twisting, expected, 2e-4 * expected);
  EXPECT_EQ(d.dissipated().rolling, 0.0);
}

TEST(ContactLaw, NormalLoadUnloadCycleStoresOneOverErOfTheWork) {
  Driver d;
  const double delta_top = 2e-6;
  const int steps = 1000;
  for (int i = 1; i <= steps; ++i) d.step(pair_at(delta_top * i / steps));
  const double loading_work = 0.5 * d.p.kn * delta_top * delta_top;
  EXPECT_NEAR(d.work.normal, loading_work, 1e-12 * loading_work);
  EXPECT_NEAR(d.stored.normal, loading_work / d.p.er, 1e-12 * loading_work);
  for (int i = steps - 1; i >= 1; --i) d.step(pair_at(delta_top * i / steps));
  EXPECT_NEAR(d.stored.normal, 0.0, 1e-12 * loading_work);  // f_n = 0 before delta = 0
  EXPECT_NEAR(d.dissipated().normal, loading_work * (1 - 1 / d.p.er), 1e-9 * loading_work);
  // Reloading follows the unload slope back up to delta_max with no further loss.
  for (int i = 1; i <= steps; ++i) d.step(pair_at(delta_top * i / steps));
  EXPECT_NEAR(d.dissipated().normal, loading_work * (1 - 1 / d.p.er), 1e-9 * loading_work);
}

TEST(ContactLaw, OpeningContactBooksItsStoredEnergyAsDissipated) {
  Driver d;
  d.p.mu_p = 10;  // a spring that stays loaded until the very end
  PairInput in = pair_at(1e-6);
  in.va = Vec3(0.01, 0, 0);
  for (int i = 0; i < 100; ++i) d.step(in);
  const double held = d.stored.tangential;
  ASSERT_GT(held, 0);
  const double work_before = d.work.tangential;
  ContactResult out = d.step(pair_at(-1e-7));
  EXPECT_FALSE(d.s.touching);
  EXPECT_EQ(out.stored.total(), 0.0);
  EXPECT_EQ(d.work.tangential, work_before);  // no work, so all it held counts as dissipated
  EXPECT_NEAR(d.dissipated().tangential, held, 1e-9 * held);
}

// The paper's eq. 21 read literally (the tangential_limit_work diagnostic), step by step
// against its two lines: a step that crosses the limit books the elastic area up to it and
// nothing of the slip beyond; a step that starts at the limit books f_limit times the
// increment along the spring's stretch, which is negative when it unloads.
TEST(ContactLaw, TangentialLimitWorkFollowsThePapersEq21) {
  Driver d;
  d.p.mu_r = d.p.mu_tw = 0;
  const double delta = 1e-6, limit = d.p.mu_p * d.p.kn * delta, ks = d.p.ks;
  PairInput in = pair_at(delta);
  // From rest, one step three elastic lengths long: line 2 with f_s^1 = 0.
  in.va = Vec3(3 * limit / ks / d.dt, 0, 0);
  ContactResult out = d.step(in);
  ASSERT_TRUE(d.s.sliding);
  EXPECT_NEAR(out.tangential_limit_work, 0.5 * limit * limit / ks, 1e-12 * limit * limit / ks);
  EXPECT_NEAR(d.dissipated().tangential, limit * limit / ks, 1e-9 * limit * limit / ks);
  // Starting at the limit: line 1, f_limit (delta^2 - delta^1) along the stretch ...
  const double small = 0.01 * limit / ks;
  in.va = Vec3(small / d.dt, 0, 0);
  out = d.step(in);
  EXPECT_NEAR(out.tangential_limit_work, limit * small, 1e-9 * limit * small);
  // ... zero across it ...
  in.va = Vec3(0, small / d.dt, 0);
  out = d.step(in);
  EXPECT_NEAR(out.tangential_limit_work, 0.0, 1e-9 * limit * small);
  // ... and negative back along it, where the ledger books no dissipation.
  const ModeEnergies before = d.dissipated();
  in.va = Vec3(d.s.ft.normalized()) * (small / d.dt);
  out = d.step(in);
  EXPECT_FALSE(d.s.sliding);
  EXPECT_NEAR(out.tangential_limit_work, -limit * small, 1e-6 * limit * small);
  EXPECT_NEAR(d.dissipated().tangential, before.tangential, 1e-9 * limit * small);
  // Below the limit and staying there: nothing.
  out = d.step(in);
  EXPECT_EQ(out.tangential_limit_work, 0.0);
  // Without friction the limit is zero and so is every booking.
  Driver frictionless;
  frictionless.p.mu_p = frictionless.p.mu_r = frictionless.p.mu_tw = 0;
  in.va = Vec3(0.01, 0, 0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(frictionless.step(in).tangential_limit_work, 0.0);
}

// A touching pair in rigid rotation: the tangential spring turns with the pair, keeps
// its length (and so its stored energy) and nothing is dissipated.
TEST(ContactLaw, RigidRotationIsObjective) {
  Driver d;
  d.p.mu_p = 1.0;
  const double delta = 1e-6, gap = 2 * 100e-6 - delta;
  // Pre-load the tangential and rolling springs by a short stick phase.
  PairInput in = pair_at(delta);
  in.va = Vec3(0.01, 0.004, 0);
  in.wa = Vec3(0.5, -2.0, 0);
  for (int i = 0; i < 50; ++i) d.step(in);
  const double ft0 = d.s.ft.norm(), mr0 = d.s.mr.norm();
  const ModeEnergies dissipated0 = d.dissipated();
  ASSERT_GT(ft0, 0);
  ASSERT_LT(ft0, d.p.mu_p * d.p.kn * delta);  // sticking, below the limit
  const Vec3 ft_body = d.s.ft, mr_body = d.s.mr;

  // Rigid rotation with angular velocity omega about an axis oblique to n, with the
  // kinematics velocity Verlet hands the law: positions at the end of the step, centre
  // velocities at its middle (the chord over the step).
  const Vec3 omega = Vec3(3.0, -1.0, 2.0).normalized() * 4000.0;  // rad/s
  const int steps = 2000;  // omega dt = 4e-4 rad per step, 0.8 rad in all
  const auto normal_at = [&](int i) {
    return Eigen::AngleAxisd(omega.norm() * d.dt * i, omega.normalized()) * Vec3(0, 0, 1);
  };
  for (int i = 1; i <= steps; ++i) {
    const Vec3 n = normal_at(i), chord = 0.5 * gap * (n - normal_at(i - 1));
    in.n = n;
    in.va = chord / d.dt;  // centre of mass at rest
    in.vb = -chord / d.dt;
    in.wa = in.wb = omega;
    d.step(in);
  }
  const Eigen::AngleAxisd total(omega.norm() * d.dt * steps, omega.normalized());
  // The tangential spring sees the contact points' motion from half-step velocities and
  // a reconstructed mid-step geometry, exact to second order: measured 8e-5 change of
  // |ft| here (it was 0.18 when the increments paired these velocities with the new
  // geometry, a first-order error); the rolling spring's increment has no such term.
  EXPECT_NEAR(d.s.ft.norm(), ft0, 1e-3 * ft0);
  EXPECT_NEAR(d.s.mr.norm(), mr0, 1e-12 * mr0);
  EXPECT_NEAR((d.s.ft - total * ft_body).norm(), 0.0, 1e-3 * ft0);
  EXPECT_NEAR((d.s.mr - total * mr_body).norm(), 0.0, 1e-3 * mr0);
  EXPECT_NEAR(d.dissipated().tangential, dissipated0.tangential, 1e-9 * d.stored.tangential);
  EXPECT_NEAR(d.dissipated().rolling, dissipated0.rolling, 1e-9 * d.stored.rolling);
}

}  // namespace
}  // namespace gransweep
