// Contacts in sustained contact crossing periodic faces at high speed keep their
// history. Three spheres compressed into a periodic chain along x (every contact,
// including the one across the x face, overlaps by delta0 and holds f_n = K_n delta0
// for ever) all spin at w0 about y: every contact slides at 2 w R', and the Coulomb
// torques spin the chain down at the analytic rate until the tangential springs stick
// at their limit. The same chain drifting at 370 m/s through all three faces (over a
// thousand crossings, a neighbour rebuild every six steps) must do exactly the same.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

constexpr double kR = 100e-6, kDelta0 = 1e-6, kW0 = 2e5;  // m, m, rad/s
constexpr double kMuP = 0.1;

// Elastic normal spring, no damping, and Table 1 rolling and twisting springs: a
// compressed chain without rolling resistance buckles sideways (zig-zag modes that roll
// without slip cost no energy), so the resting chain would stay straight only by exact
// symmetry and the drifting one, whose round-off differs, would not. The rolling and
// twisting springs carry nothing here: the spheres all spin alike (w_A - w_B = 0).
ContactParams sliding_law() {
  ContactParams c = frictionless_elastic();  // E_r = 1, no damping
  c.mu_p = kMuP;
  c.mu_r = c.mu_tw = 0.4;  // K_r = K_tw = 1e-2 N m/rad
  return c;
}

double dt_of() {
  return 0.15 * std::sqrt(0.4 * mass_of(kR) * kR * kR / sliding_law().kr);  // rolling limit
}

System spinning_chain(const Vec3& drift) {
  const double spacing = 2 * kR - kDelta0;
  Box box;
  box.size = Vec3(3 * spacing, 1e-3, 1e-3);  // x: 597 um > 2 (2 R + skin) = 480 um
  Particles p;
  for (int k = 0; k < 3; ++k)
    p.add(Vec3(k * spacing + 0.5 * spacing, 0.5e-3, 0.5e-3), drift, Vec3(0, kW0, 0), kR, kDensity);
  return System(box, p, sliding_law(), SystemConfig{dt_of(), 0.4 * kR, 0.5});
}

TEST(PeriodicCrossing, SlidingChainDriftingThroughTheFacesKeepsItsContactHistory) {
  const Vec3 drift(291.0, -183.0, 129.0);  // m/s
  System resting = spinning_chain(Vec3::Zero());
  System moving = spinning_chain(drift);
  ASSERT_EQ(resting.touching_count(), 3u);  // the chain closes across the x face

  // Analytic spin-down: each sphere feels mu_p f_n at both contacts, lever arm R' =
  // R - delta0 / 2, so dw/dt = -2 R' mu_p K_n delta0 / I until w = 0; then the three
  // springs hold mu_p f_n each.
  const double fn = sliding_law().kn * kDelta0;
  const double inertia = 0.4 * mass_of(kR) * kR * kR;
  const double alpha = 2 * (kR - 0.5 * kDelta0) * kMuP * fn / inertia;
  const double t_stop = kW0 / alpha;
  const double ke0 = 3 * 0.5 * inertia * kW0 * kW0;
  const double held = 3 * std::pow(kMuP * fn, 2) / (2 * sliding_law().ks);

  const int steps = 60000;  // 6e-4 s: the slide ends after 3.7e-5 s
  int stop_step = -1, crossings = 0;
  double worst_w = 0, worst_d = 0, w_error = 0;
  for (int k = 1; k <= steps; ++k) {
    const std::vector<Vec3> before = moving.particles().x;
    resting.step();
    moving.step();
    ASSERT_EQ(moving.touching_count(), 3u) << "step " << k;
    for (int p = 0; p < 3; ++p) {
      const Vec3 jump = moving.particles().x[p] - before[p];
      for (int a = 0; a < 3; ++a) crossings += std::abs(jump[a]) > 0.5 * moving.box().size[a];
      worst_w = std::max(worst_w, (moving.particles().w[p] - resting.particles().w[p]).norm());
    }
    const double t = k * dt_of();
    if (t < t_stop)
      w_error = std::max(w_error, std::abs(resting.particles().w[0][1] - (kW0 - alpha * t)));
    if (stop_step < 0 && resting.particles().w[0][1] <= 0) stop_step = k;
    worst_d = std::max(worst_d, std::abs(moving.ledger().dissipated().tangential -
                                         resting.ledger().dissipated().tangential));
  }
  const EnergyLedger& L = moving.ledger();
  std::printf(
      "stop at step %d (analytic %.1f), %d face crossings, %zu neighbour builds; max |w "
      "- analytic| %.3e rad/s; dissipated / KE0 %.8f (analytic %.8f); stored tangential "
      "+ spin %.4e J (analytic %.4e); max |w_moving - w_resting| %.2e rad/s, max |D_moving - "
      "D_resting| / KE0 %.2e; balance error %.2e\n",
      stop_step, t_stop / dt_of(), crossings, moving.neighbors().builds(), w_error,
      L.dissipated().tangential / ke0, 1 - held / ke0, L.stored.tangential + L.kinetic_rotational,
      held, worst_w, worst_d / ke0, L.balance_error());
  // Measured: 1438 crossings, 10001 builds; stop at step 3722 (analytic 3720.5); max
  // |w - analytic| 38 rad/s (1.9e-4 w0); dissipated / KE0 0.99966219 (analytic
  // 0.99966217); the drifting chain's spins within 3.9e-9 rad/s (2e-14 w0) and its
  // dissipation within 2.5e-14 KE0 of the resting chain's; balance error 2.1e-11.
  EXPECT_GT(crossings, 1000);
  EXPECT_GT(moving.neighbors().builds(), 5000u);
  // The slide: w(t) linear and the stop at the analytic step.
  EXPECT_LT(w_error, 1e-3 * kW0);
  EXPECT_NEAR(stop_step, t_stop / dt_of(), 2.0);
  // Everything the spin held went into sliding except what the springs hold at their
  // limit; after the stop that energy swings between the springs and the spin (about
  // 3.7e3 rad/s) without loss through every crossing of the stick phase.
  EXPECT_NEAR(L.dissipated().tangential / ke0, 1 - held / ke0, 1e-6);
  EXPECT_NEAR(L.stored.tangential + L.kinetic_rotational, held, 1e-3 * held);  // measured 1e-5
  // Galilean invariance: the drifting chain is the resting one.
  EXPECT_LT(worst_w, 1e-10 * kW0);
  EXPECT_LT(worst_d, 1e-12 * ke0);
  EXPECT_LT(L.balance_error(), 1e-9);
  for (int p = 0; p < 3; ++p)
    EXPECT_LT((moving.particles().v[p] - drift - resting.particles().v[p]).norm(), 1e-9);
}

}  // namespace
}  // namespace gransweep::testing
