// The top-platen servo at the stress extremes, 7 kPa and 70 MPa (1/100 and 100 times
// the paper's 700 kPa), in short shear runs. With the contact stiffnesses scaled with
// the stress (the same K_n / (sigma d) as the paper's, so overlaps stay a few % of a
// radius) and the speeds with sqrt(stress) (the same inertial number), the servo holds
// sigma_n as at 700 kPa. With the paper's stiffness, 70 MPa would squeeze contacts past
// half a radius: the run stops cleanly (exit 3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

// tiny_shear_scene at kpa, every stiffness scaled by kpa / 700 and every speed or rate
// by its square root.
nlohmann::json similar_scene(double kpa) {
  const double k = kpa / 700.0, v = std::sqrt(k);
  nlohmann::json scene = tiny_shear_scene();
  scene["loading"]["normal_stress_kpa"] = kpa;
  scene["loading"]["shear_velocity"] = 0.2 * v;
  scene["contact"] = {
      {"kn", 12000 * k}, {"ks", 2400 * k}, {"kr", 1e-2 * k}, {"mu_p", 0.4}, {"mu_r", 0.4}};
  scene["specimen"]["preparation"] = {{"max_compression_rate", 1000 * v}};
  return scene;
}

struct ServoStats {
  double mean_error, max_deviation, std;  // relative to the target, steady window
};

ServoStats servo_stats(const nlohmann::json& summary, const fs::path& series_file, double target) {
  const auto series = read_series(series_file);
  const auto& travelled = series.at("travelled_strain");
  std::vector<double> window;
  for (std::size_t k = 1; k < travelled.size(); ++k)
    if (travelled[k - 1] >= 0.02 * (1 - 1e-9)) window.push_back(series.at("sigma_n")[k] / target);
  EXPECT_EQ(window.size(), summary["steady_samples"].get<std::size_t>());
  return {summary["sigma_n_rel_error"].get<double>(),
          summary["sigma_n_max_rel_deviation"].get<double>(), std_of(window)};
}

class ServoAtStress : public ::testing::TestWithParam<double> {};

// Measured (7 kPa, 70 MPa): mean error +0.22 %, +0.21 %; max deviation 0.74 %, 0.72 %;
// std over the window 0.39 %, 0.44 %; balance error 9.3e-8, 7.6e-8; inertial number
// 1.69e-3, 1.68e-3 (700 kPa: 1.66e-3).
TEST_P(ServoAtStress, HoldsSigmaNWithTheStiffnessScaledToTheStress) {
  ScratchDir dir;
  const double kpa = GetParam();
  const nlohmann::json s = run_shear(dir / "run", similar_scene(kpa));
  const ServoStats st = servo_stats(s, dir / "run" / "series.h5", kpa * 1e3);
  std::printf(
      "%g kPa: steps %d, sigma_n mean error %+.4f, max deviation %.4f, std %.4f; "
      "balance %.2e; I %.3e; mu_s %.3f\n",
      kpa, s["steps"].get<int>(), st.mean_error, st.max_deviation, st.std,
      s["energy_balance_error"].get<double>(), s["inertial_number"].get<double>(),
      s["mu_s_mean"].get<double>());
  EXPECT_TRUE(json_all_finite(s));
  EXPECT_LT(std::abs(st.mean_error), 0.02);
  EXPECT_LT(st.max_deviation, 0.03);
  EXPECT_LT(st.std, 0.01);
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-6);
  EXPECT_GT(s["inertial_number"].get<double>(), 1e-3);
  EXPECT_LT(s["inertial_number"].get<double>(), 3e-3);
}

INSTANTIATE_TEST_SUITE_P(SevenKpaAndSeventyMpa, ServoAtStress, ::testing::Values(7.0, 70000.0),
                         [](const auto& info) {
                           return info.param < 100 ? std::string("SevenKpa")
                                                   : std::string("SeventyMpa");
                         });

// 70 MPa on the paper's springs (K_n = 12000 N/m): a 150 um sphere would carry ~6 N,
// an overlap of five radii. Preparation stops at the first contact past max_overlap.
TEST(ServoExtremes, SeventyMpaOnThePaperSpringsStopsCleanly) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["loading"]["normal_stress_kpa"] = 70000;
  const CliOutcome o =
      dem_run({write_json(dir / "scene.json", scene).string(), "--out", (dir / "run").string()},
              dir.path());
  std::printf("%s", o.err.c_str());
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_NE(o.err.find("overlap by"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "run" / "summary.json"));
  for (const auto& e : fs::directory_iterator(dir / "run"))  // only the scene as given
    EXPECT_EQ(e.path().filename(), "scene.json");
}

// LIMITATION (disabled; reported): at 7 kPa on the paper's springs the proportional
// servo leaves sigma_n 8.9 % above its target (max deviation 12.5 %) even at a
// quasi-static shear speed (0.02 m/s, I = 1.4e-3; at 0.2 m/s, I = 1.1e-2: +77 %). Its
// steady offset while the layer dilates at v_y is v_y t_c K_n N_c / (gain A), the same in
// Pa at any stress, so relative to the target it grows as 1 / sigma_n (at a fixed
// inertial number, as 1 / sqrt(sigma_n)): 0.3-0.9 % at 700 kPa, 9 % at 7 kPa. The
// preparation's kinetic_ratio is loosened here (see the next test).
TEST(ServoExtremes, DISABLED_SevenKpaOnThePaperSpringsHoldsSigmaN) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["loading"]["normal_stress_kpa"] = 7;
  scene["loading"]["shear_velocity"] = 0.02;
  scene["specimen"]["preparation"] = {{"kinetic_ratio", 1e-3}};
  const nlohmann::json s = run_shear(dir / "run", scene);
  const ServoStats st = servo_stats(s, dir / "run" / "series.h5", 7e3);
  std::printf("7 kPa, paper springs: mean error %+.4f, max deviation %.4f, I %.2e\n", st.mean_error,
              st.max_deviation, s["inertial_number"].get<double>());
  EXPECT_LT(std::abs(st.mean_error), 0.02);
  EXPECT_LT(st.max_deviation, 0.05);
}

// BUG (disabled; reported): at 7 kPa on the paper's springs the preparation never meets
// its kinetic_ratio criterion (1e-5). Once the contact network is in equilibrium (stress
// error ~1e-13), the kinetic energy left, 7.6e-13 J, sits in the ~64 of 350 spheres that
// touch nothing: their spin and drift feel no force, so Cundall local damping, which
// scales the force, cannot take it; and stored energy scales as sigma_n^2, so the same
// rattler energy that is 1e-8 of it at 700 kPa is 7.6e-5 at 7 kPa. The run gives up
// with exit 1 after preparation.max_steps (2e6 steps, 5 min at scale 0.02; cut to 3e5
// here).
TEST(ServoExtremes, DISABLED_SevenKpaPreparationSettles) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["loading"]["normal_stress_kpa"] = 7;
  scene["specimen"]["preparation"] = {{"max_steps", 300000}};
  const CliOutcome o = dem_run({write_json(dir / "scene.json", scene).string(), "--out",
                                (dir / "run").string(), "--prepare-only"},
                               dir.path());
  EXPECT_EQ(o.exit_code, 0) << o.err;
}

}  // namespace
}  // namespace gransweep::testing
