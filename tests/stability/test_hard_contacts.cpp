// The contact-law extremes: an elastic normal spring (E_r = 1) and a very hysteretic one
// (E_r = 10), each without damping and overdamped (beta = 1, critical on the unload
// branch). A head-on impact gives the analytic restitution and energy split, a
// frictional, rotating gas at the default dt_safety stays finite and closes its ledger,
// and so do short shear runs with either normal spring.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "gransweep/scene.hpp"
#include "gransweep/shear_run.hpp"
#include "gransweep/stable_dt.hpp"
#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

struct LawCase {
  double er, damping;
};

void PrintTo(const LawCase& c, std::ostream* os) {
  *os << "E_r " << c.er << ", beta " << c.damping;
}

std::string case_name(const ::testing::TestParamInfo<LawCase>& info) {
  return "Er" + std::to_string(static_cast<int>(info.param.er)) + "Damping" +
         std::to_string(static_cast<int>(info.param.damping));
}

// Head-on impact of two equal spheres, analytically (docs/physics.md, section 1). Loading is on
// the virgin branch, undamped: overlap D = v0 / w_n. Unloading starts at D with zero
// speed on the branch of stiffness K_u = E_r K_n, whose force vanishes D / E_r before
// D. Without damping it gives back f_n^2 / (2 K_u) = KE0 / E_r: e = sqrt(1 / E_r).
// With critical damping (beta = 1, c_n = 2 sqrt(m* K_u)) the unload overlap is
// x0 (1 + w t) e^(-w t) (x0 = D / E_r, w = w_u), the total force K_u x + c x'
// = K_u x0 e^(-w t) (1 - w t) reaches zero at w t = 1, where the damper may not pull, so
// the pair leaves with x0 w / e: e = exp(-1) / sqrt(E_r).
struct Analytic {
  double restitution, dissipated_normal, damped_normal;  // energies / KE0
};
Analytic analytic(const LawCase& c) {
  const double e = (c.damping > 0 ? std::exp(-1.0) : 1.0) / std::sqrt(c.er);
  const double unload = 1.0 / c.er;  // the energy the unload branch holds, / KE0
  return {e, 1.0 - unload, unload - e * e};
}

struct Impact {
  double restitution, dissipated_normal, damped_normal, balance_error;
};

// dt in units of sqrt(m / K_u) of one sphere.
Impact head_on(const LawCase& lc, double dt_fraction) {
  const double r = 100e-6, speed = 0.5;
  ContactParams c = frictionless_elastic();
  c.er = lc.er;
  c.damping = lc.damping;
  const double dt = dt_fraction * std::sqrt(mass_of(r) / c.ku());
  Box box;
  box.size = Vec3(4e-3, 4e-3, 4e-3);
  Particles p;
  const double gap = 0.1 * r;
  p.add(Vec3(2e-3 - r - gap / 2, 2e-3, 2e-3), Vec3(speed, 0, 0), Vec3::Zero(), r, kDensity);
  p.add(Vec3(2e-3 + r + gap / 2, 2e-3, 2e-3), Vec3(-speed, 0, 0), Vec3::Zero(), r, kDensity);
  System s(box, p, c, SystemConfig{dt, 0.4 * r, 0.5});
  const double ke0 = s.ledger().kinetic();
  bool touched = false;
  for (int k = 0; k < 10000000; ++k) {
    s.step();
    touched = touched || s.touching_count() > 0;
    if (touched && s.touching_count() == 0) break;
  }
  EXPECT_TRUE(touched);
  const double v_rel = s.particles().v[1][0] - s.particles().v[0][0];
  const EnergyLedger& L = s.ledger();
  return {v_rel / (2 * speed), L.dissipated().normal / ke0, L.damped_normal / ke0,
          L.balance_error()};
}

class ContactLawExtremes : public ::testing::TestWithParam<LawCase> {};

TEST_P(ContactLawExtremes, HeadOnImpactMatchesTheAnalyticRestitution) {
  const LawCase lc = GetParam();
  const Analytic a = analytic(lc);
  const Impact fine = head_on(lc, 0.005);
  const Impact coarse = head_on(lc, 0.15);  // the default dt_safety
  std::printf(
      "E_r %.0f beta %.0f: e analytic %.5f, dt 0.005: %.5f (D_n %.5f damped %.5f balance %.1e), "
      "dt 0.15: %.5f (balance %.1e)\n",
      lc.er, lc.damping, a.restitution, fine.restitution, fine.dissipated_normal,
      fine.damped_normal, fine.balance_error, coarse.restitution, coarse.balance_error);
  // Measured at dt 0.005: e within 0.12 % of analytic (exact without damping), D_n / KE0
  // within 1e-5, damped / KE0 within 4e-4 (0.86433 vs 0.86466), balance error <= 1.3e-5.
  EXPECT_NEAR(fine.restitution, a.restitution, 0.005 * a.restitution);
  EXPECT_NEAR(fine.dissipated_normal, a.dissipated_normal, 1e-3);
  EXPECT_NEAR(fine.damped_normal, a.damped_normal, 2e-3);
  EXPECT_LT(fine.balance_error, 1e-4);
  // At the default dt_safety (a contact of about 10 steps): e off by up to 4.8 % with
  // damping (0.1219 vs 0.1163), 0.3 % without; balance error up to 9.8e-3 (E_r = 1).
  EXPECT_NEAR(coarse.restitution, a.restitution, 0.1 * a.restitution);
  EXPECT_LT(coarse.balance_error, 2e-2);
}

// A rotating, frictional gas with every effect on (sliding, rolling, twisting) at the
// default dt_safety 0.15 of the (rolling-limited) stable step.
TEST_P(ContactLawExtremes, FrictionalGasStaysFiniteAndClosesItsLedger) {
  const LawCase lc = GetParam();
  const GasSpec g{.count = 150,
                  .r_min = 60e-6,
                  .r_max = 150e-6,
                  .solid_fraction = 0.3,
                  .speed = 1.0,
                  .spin = 2000.0,
                  .seed = 17};
  auto [box, particles] = make_gas(g);
  ContactParams c;  // Table 1: mu_p = mu_r = mu_tw = 0.4, K_r = K_tw = 1e-2
  c.er = lc.er;
  c.damping = lc.damping;
  const StableStep stable = estimate_stable_step(c, particles);
  System s(box, particles, c, SystemConfig{0.15 * stable.dt, 0.4 * 60e-6, 0.5});
  const double e0 = s.ledger().kinetic() + s.ledger().stored.total();
  double worst_gain = -1;
  std::size_t contacts_seen = 0;
  for (int k = 1; k <= 50000; ++k) {
    s.step();
    const double e = s.ledger().kinetic() + s.ledger().stored.total();
    worst_gain = std::max(worst_gain, (e - e0) / e0);
    if (k % 100 == 0) contacts_seen += s.touching_count();
  }
  const EnergyLedger& L = s.ledger();
  const double lost = 1.0 - (L.kinetic() + L.stored.total()) / e0;
  std::printf(
      "E_r %.0f beta %.0f gas (%s-limited): contacts seen %zu, energy lost %.3f, max gain "
      "%.2e, balance error %.2e, sliding share %.3f\n",
      lc.er, lc.damping, std::string(to_string(stable.limiting_mode)).c_str(), contacts_seen, lost,
      worst_gain, L.balance_error(), L.dissipated().tangential / (e0 * lost));
  EXPECT_GT(contacts_seen, 200u);
  for (std::size_t p = 0; p < s.particles().size(); ++p) {
    ASSERT_TRUE(std::isfinite(s.particles().v[p].norm() + s.particles().w[p].norm())) << p;
  }
  // Measured: balance error 2.6e-7 to 7.4e-7; kinetic + stored never above its start.
  EXPECT_LT(L.balance_error(), 1e-5);
  EXPECT_LT(worst_gain, 1e-6);  // nothing pumps energy in
  EXPECT_GT(lost, 0.0);
  EXPECT_GT(L.dissipated().tangential, 0.0);
}

INSTANTIATE_TEST_SUITE_P(ElasticAndHysteretic, ContactLawExtremes,
                         ::testing::Values(LawCase{1, 0}, LawCase{10, 0}, LawCase{1, 1},
                                           LawCase{10, 1}),
                         case_name);

// Shear with either normal spring, undamped; each prepares its own specimen (the
// preparation uses the scene's E_r and damping). Measured: E_r = 1: balance error
// 6.6e-8, sigma_n -0.09 % (max deviation 0.20 %), mu_consistency -4.6e-5; E_r = 10:
// 8.6e-8, -0.10 % (1.2 %), -1.9e-5. The balance error depends on the trajectory, which
// another build's rounding changes: the ASan/UBSan build (-O2) gives 1.6e-6 at E_r = 1.
// So its bound is 1e-5, as for the contact-law cases; a missing ledger term is ~1e-2.
class ShearWithNormalSpring : public ::testing::TestWithParam<double> {};

TEST_P(ShearWithNormalSpring, StaysFiniteHoldsSigmaNAndClosesTheLedger) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["contact"]["er"] = GetParam();
  scene["contact"]["damping"] = 0.0;
  const nlohmann::json s = run_shear(dir / "run", scene);
  std::printf(
      "E_r %.0f shear: steps %d (%s-limited) balance %.2e sigma_n %.4f max dev %.4f "
      "consistency %.2e mu_s %.3f\n",
      GetParam(), s["steps"].get<int>(), s["time_step"]["limiting_mode"].get<std::string>().c_str(),
      s["energy_balance_error"].get<double>(), s["sigma_n_rel_error"].get<double>(),
      s["sigma_n_max_rel_deviation"].get<double>(), s["mu_consistency"].get<double>(),
      s["mu_s_mean"].get<double>());
  EXPECT_TRUE(json_all_finite(s));
  EXPECT_EQ(count_non_finite_in_h5(dir / "run" / "series.h5"), 0u);
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-5);
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.01);
  EXPECT_LT(s["sigma_n_max_rel_deviation"].get<double>(), 0.04);
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), 5e-4);
  EXPECT_EQ(s["energy"]["damped"]["normal"].get<double>(), 0.0);
  EXPECT_EQ(s["energy"]["damped"]["tangential"].get<double>(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(ElasticAndHysteretic, ShearWithNormalSpring, ::testing::Values(1.0, 10.0),
                         [](const auto& info) {
                           return "Er" + std::to_string(static_cast<int>(info.param));
                         });

// BUG (disabled until fixed in core): with strong viscous damping the top-platen servo
// chatters and the ledger does not close. The servo sizes its per-step correction on the
// platen contacts' spring stiffness alone (PlatenServo::velocity: v = gain (sigma -
// target) A / (K_n N_c dt)), but each damped platen contact answers the platen's speed
// within the same step with c_n v, c_n = 2 beta sqrt(m* K_u), here about 25 beta times
// the spring's K_n v dt. From beta ~ 0.7 (E_r = 1, servo_gain 1.5) the loop gain passes
// 2: the platen's y speed flips sign nearly every step at its cap (+-2 m/s), contacts at
// the platen open and close within single steps, and the ledger leaks at first order in
// dt. Measured here at beta = 1 (E_r = 1, specimen prepared at the default beta 0.1):
// energy_balance_error 1.8e-2, mu_consistency 1.4e-2, damped.normal = -2.6e-6 J (a
// damper that gives energy back). At E_r = 10 (on an E_r = 10 specimen): balance error
// 4.9e-2, sigma_n 16 % below its target, damped.normal = -6.3e-5 J. beta = 0.5 closes
// to 1.5e-7, and so does beta = 1 with servo_gain 0.5 (5.3e-7). A specimen prepared
// with beta = 1 never settles under the same servo (exit 1 after preparation.max_steps = 2e6
// steps, 3.6 min at scale 0.02).
TEST(ContactLawShear, DISABLED_OverdampedShearHoldsSigmaNAndClosesTheLedger) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["contact"]["er"] = 1.0;
  prepare_specimen_only(load_scene_text(scene.dump()), (dir / "specimen").string());
  scene["specimen"]["file"] = (dir / "specimen" / "specimen.h5").string();
  scene["contact"]["damping"] = 1.0;
  const nlohmann::json s = run_shear(dir / "run", scene);
  std::printf("beta 1 shear: balance %.2e consistency %.2e sigma_n %.4f damped normal %.3e J\n",
              s["energy_balance_error"].get<double>(), s["mu_consistency"].get<double>(),
              s["sigma_n_rel_error"].get<double>(), s["energy"]["damped"]["normal"].get<double>());
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-5);
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), 1e-3);
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.02);
  EXPECT_GE(s["energy"]["damped"]["normal"].get<double>(), 0.0);
}

}  // namespace
}  // namespace gransweep::testing
