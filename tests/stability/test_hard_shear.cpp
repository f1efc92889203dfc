// Short shear runs at the friction extremes: frictionless spheres (mu_p = mu_r = mu_tw =
// 0) and very rough ones (mu_p = mu_r = 0.8) on one tiny specimen. Both stay finite,
// close the ledger and hold sigma_n; the frictionless layer's slip friction is far below
// the rough one's.
#include <gtest/gtest.h>

#include <cstdio>

#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

struct FrictionRuns {
  nlohmann::json frictionless, rough;
};

// Both runs shear the one specimen (the preparation friction is the scene's
// specimen.preparation one, the same for both), prepared by the first run.
FrictionRuns friction_extremes(const ScratchDir& dir) {
  nlohmann::json scene = tiny_shear_scene(0.03, 3);
  scene["loading"]["max_strain"] = 0.08;
  scene["loading"]["steady_from"] = 0.03;
  scene["contact"] = {{"mu_p", 0.8}, {"mu_r", 0.8}};
  FrictionRuns out;
  out.rough = run_shear(dir / "rough", scene);
  scene["specimen"]["file"] = (dir / "rough" / "specimen.h5").string();
  scene["contact"] = {{"mu_p", 0.0}, {"mu_r", 0.0}, {"mu_tw", 0.0}};
  out.frictionless = run_shear(dir / "frictionless", scene);
  return out;
}

void print(const char* name, const nlohmann::json& s) {
  std::printf(
      "%s: steps %d dt %.3e (%s) mu_s %.4f +- %.4f mu_e %.4f mu_d %.4f balance %.3e "
      "consistency %.2e sigma_n rel error %.4f max dev %.4f\n",
      name, s["steps"].get<int>(), s["dt"].get<double>(),
      s["time_step"]["limiting_mode"].get<std::string>().c_str(), s["mu_s_mean"].get<double>(),
      s["mu_s_sem"].get<double>(), s["mu_e_mean"].get<double>(), s["mu_d_mean"].get<double>(),
      s["energy_balance_error"].get<double>(), s["mu_consistency"].get<double>(),
      s["sigma_n_rel_error"].get<double>(), s["sigma_n_max_rel_deviation"].get<double>());
}

// Bounds per run; each is the value measured at this commit times a stated margin.
struct Bounds {
  double balance_error, consistency;
};

void expect_stable_run(const nlohmann::json& s, const fs::path& run_dir, const Bounds& b) {
  EXPECT_TRUE(json_all_finite(s));
  EXPECT_EQ(count_non_finite_in_h5(run_dir / "series.h5"), 0u);
  EXPECT_LT(s["energy_balance_error"].get<double>(), b.balance_error);
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), b.consistency);
  // Measured -0.27 % (frictionless) and +0.94 % (rough); max deviation 2.8 % and 1.5 %.
  // The frictionless maximum depends on the realization: a change of rounding alone (FMA
  // contraction moved by the eq. 21 diagnostic) took it from 3.1 % to 5.3 %, hence 8 %.
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.02);
  EXPECT_LT(s["sigma_n_max_rel_deviation"].get<double>(), 0.08);
}

TEST(HardShear, FrictionlessAndVeryRoughRunsStayStableAndOrdered) {
  ScratchDir dir;
  const FrictionRuns runs = friction_extremes(dir);
  print("frictionless", runs.frictionless);
  print("rough 0.8", runs.rough);
  std::printf("rough: tangential share of dissipation %.3f\n",
              runs.rough["energy_fraction"]["tangential"].get<double>());
  // Frictionless: balance error 4.8e-4 (x2 margin), consistency -3.2e-4 (x6). Releasing the
  // friction the specimen was prepared with collapses it at first (kinetic energy 1.6e-5 J within
  // the first 0.25 % of strain, 7 % of the run's whole boundary work), and those fast collisions
  // close the ledger only at second order in dt: see
  // ResidualOfTheFrictionlessCollapseIsSecondOrderInDt.
  expect_stable_run(runs.frictionless, dir / "frictionless", {1e-3, 2e-3});
  // Rough: balance error 7.5e-8 (x13), consistency -3.3e-5 (x6).
  expect_stable_run(runs.rough, dir / "rough", {1e-6, 2e-4});

  // Frictionless: no tangential, rolling or twisting mode acts, so none stores or
  // dissipates anything and the stable step is the normal spring's.
  const nlohmann::json& f = runs.frictionless;
  EXPECT_EQ(f["time_step"]["limiting_mode"], "normal");
  for (const char* mode : {"tangential", "rolling", "twisting"}) {
    EXPECT_EQ(f["energy"]["dissipated"][mode].get<double>(), 0.0) << mode;
    EXPECT_EQ(f["energy"]["stored"][mode].get<double>(), 0.0) << mode;
  }
  // mu_s measured 0.151 +- 0.015 (frictionless) and 0.788 +- 0.047 (rough).
  const double mu0 = f["mu_s_mean"].get<double>(), mu8 = runs.rough["mu_s_mean"].get<double>();
  EXPECT_GT(mu0, 0.05);
  EXPECT_LT(mu0, 0.25);
  EXPECT_GT(mu8, 0.6);
  EXPECT_LT(mu0, 0.3 * mu8);  // measured ratio 0.19
  // Sliding takes a real share of the rough layer's dissipation (measured 0.41).
  EXPECT_GT(runs.rough["energy_fraction"]["tangential"].get<double>(), 0.2);
}

// The frictionless run's residual is an accuracy limit, not an instability: halving
// dt_safety divides it by four (measured 4.78e-4 -> 1.27e-4, ratio 3.77; and 3.04e-5 at
// 0.0375, ratio 4.17).
TEST(HardShear, ResidualOfTheFrictionlessCollapseIsSecondOrderInDt) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene(0.03, 3);
  scene["loading"]["max_strain"] = 0.08;
  scene["loading"]["steady_from"] = 0.03;
  scene["contact"] = {{"mu_p", 0.0}, {"mu_r", 0.0}, {"mu_tw", 0.0}};
  const nlohmann::json coarse = run_shear(dir / "coarse", scene);
  scene["specimen"]["file"] = (dir / "coarse" / "specimen.h5").string();
  scene["numerics"]["dt_safety"] = 0.075;
  const nlohmann::json fine = run_shear(dir / "fine", scene);
  const double ratio =
      coarse["energy_balance_error"].get<double>() / fine["energy_balance_error"].get<double>();
  std::printf("balance error dt_safety 0.15: %.3e  0.075: %.3e  ratio %.2f\n",
              coarse["energy_balance_error"].get<double>(),
              fine["energy_balance_error"].get<double>(), ratio);
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

}  // namespace
}  // namespace gransweep::testing
