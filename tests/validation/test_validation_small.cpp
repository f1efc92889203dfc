// Small versions of the validation checks of docs/validation.md, run in CI. Four short
// runs at 875 spheres (scale 0.05), made once for the whole suite:
//   frictionless: the rigid-limit frictionless scene (kappa ~ 1e4) at I ~ 1e-2;
//   slow, fast: frictional spheres (mu_p 0.4, mu_r 0) at I ~ 1e-3 and 3e-2, on one
//   specimen;
//   paper: the paper's base case (quick.json) over the paper's 25 % strain.
// They assert what the full campaigns showed, with this size's noise: no dilatancy of
// frictionless spheres in steady flow (Peyneau & Roux 2008), mu rising with I where the
// servo holds sigma_n, the paper's accounting (eq. 20, no stored term) closing against
// the boundary work where ours without the stored term does not, and its eqs. 20-22 read
// literally not closing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

class ValidationSmall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_suite_dir("validation");
    const fs::path scenes = fs::path(GRANSWEEP_SOURCE_DIR) / "sweeps/scenes";

    // Frictionless, rigid limit: the campaign's scene at half its size, I ~ 1e-2 (the
    // velocity scaled with the layer height), a shorter run.
    nlohmann::json f = nlohmann::json::parse(read_text(scenes / "validation-frictionless.json"));
    f["specimen"]["scale"] = 0.05;
    f["loading"]["shear_velocity"] = 0.172 * std::cbrt(0.5);
    f["loading"]["max_strain"] = 0.4;
    f["loading"]["steady_from"] = 0.2;
    runs_["frictionless"] = run_shear(dir_ / "frictionless", f);

    // Frictional without rolling resistance, slow then fast, on one specimen.
    nlohmann::json s = nlohmann::json::parse(read_text(scenes / "validation-frictional.json"));
    s["specimen"]["scale"] = 0.05;
    s["contact"]["mu_r"] = 0.0;
    s["loading"]["max_strain"] = 0.5;
    s["loading"]["steady_from"] = 0.25;
    s["loading"]["shear_velocity"] = 0.227 * std::cbrt(0.5);
    runs_["slow"] = run_shear(dir_ / "slow", s);
    s["specimen"]["file"] = (dir_ / "slow" / "specimen.h5").string();
    s["loading"]["shear_velocity"] = 6.8 * std::cbrt(0.5);
    runs_["fast"] = run_shear(dir_ / "fast", s);

    // The paper's protocol: its parameters, 25 % strain from the prepared specimen.
    nlohmann::json q = nlohmann::json::parse(read_text(scenes / "quick.json"));
    q["specimen"]["scale"] = 0.05;
    q["loading"]["shear_velocity"] = 0.25 * std::cbrt(0.5);
    runs_["paper"] = run_shear(dir_ / "paper", q);
    for (const auto& [name, r] : runs_) {
      std::printf(
          "%-12s I %.2e  mu_s %.4f +- %.4f  mu_d %+.4f  solid fraction %.4f "
          "(prepared %.4f)  sigma_n error %+.4f\n",
          name.c_str(), r["inertial_number"].get<double>(), r["mu_s_mean"].get<double>(),
          r["mu_s_sem"].get<double>(), r["mu_d_mean"].get<double>(),
          r["solid_fraction"].get<double>(), r["specimen"]["solid_fraction_periodic"].get<double>(),
          r["sigma_n_rel_error"].get<double>());
    }
  }
  static void TearDownTestSuite() { remove_suite_dir_unless_failed(dir_); }
  static double value(const std::string& run, const char* key) {
    return runs_.at(run)[key].get<double>();
  }

  static inline fs::path dir_;
  static inline std::map<std::string, nlohmann::json> runs_;
};

}  // namespace

// Peyneau & Roux: frictionless beads have macroscopic friction but no dilatancy. In
// steady flow the layer neither dilates nor compacts, and its solid fraction stays near
// the isotropic (frictionless, random close) packing it was prepared as.
TEST_F(ValidationSmall, FrictionlessSpheresHaveFrictionButNoDilatancy) {
  const std::string f = "frictionless";
  EXPECT_GT(value(f, "mu_s_mean"), 0.1);  // finite friction without friction
  EXPECT_LT(std::abs(value(f, "mu_d_mean")), std::max(0.03, 3 * value(f, "mu_d_sem")));
  const double prepared = runs_.at(f)["specimen"]["solid_fraction_periodic"].get<double>();
  EXPECT_NEAR(value(f, "solid_fraction"), prepared, 0.02);
}

// mu(I) rises from I ~ 1e-3 to 3e-2, on one specimen (paired). The servo holds sigma_n
// within 1 % of its target at I ~ 1e-3; at 3e-2 it misses that here (measured +4.9 % at
// this size; +0.2 % at 1750 spheres without rolling resistance, +1.5 % with it:
// docs/validation.md), so it is only held to the 6 % that keeps I within 3 % of nominal.
TEST_F(ValidationSmall, FrictionRisesWithTheInertialNumber) {
  EXPECT_GT(value("fast", "mu_s_mean"), value("slow", "mu_s_mean") + 0.05);
  EXPECT_LT(std::abs(value("slow", "sigma_n_rel_error")), 0.01);
  EXPECT_LT(std::abs(value("fast", "sigma_n_rel_error")), 0.06);
}

// Fig. 3: the paper sums eq. 20's normal loading work (which counts stored and given-back
// spring energy as dissipated), the other modes and the dampers, and no stored energy.
// Over the paper's 25 % strain from a dense specimen that sum closes against the boundary
// work far better than our dissipation alone, which leaves out the stored increase: the
// paper's closure, by compensation (over longer runs the overcount keeps growing).
TEST_F(ValidationSmall, PaperAccountingClosesByCompensation) {
  const nlohmann::json& e = runs_.at("paper")["energy"];
  double ours = 0;
  for (const char* m : {"normal", "tangential", "rolling", "twisting"})
    ours += e["dissipated"][m].get<double>();
  const double damped =
      e["damped"]["normal"].get<double>() + e["damped"]["tangential"].get<double>();
  const double paper =
      e["normal_loading_work"].get<double>() + e["dissipated"]["tangential"].get<double>() +
      e["dissipated"]["rolling"].get<double>() + e["dissipated"]["twisting"].get<double>() + damped;
  const double w_in = e["work_in"].get<double>();
  std::printf("paper / W_in %.3f, ours (no stored) / W_in %.3f\n", paper / w_in,
              (ours + damped) / w_in);
  EXPECT_LT(std::abs(paper / w_in - 1), 0.1);
  EXPECT_LT(std::abs(paper / w_in - 1), std::abs((ours + damped) / w_in - 1));
}

// The paper's eqs. 20-22 read literally (docs/validation.md, section 3): eq. 21 books f_limit
// times the increment of steps that start at the Coulomb limit and only the elastic area
// of a step that reaches it, so it counts less than the slip dissipation (0.55-0.62 of it
// over mu_p 0.1-0.8 in the campaigns); eq. 22 is the whole rolling and twisting spring
// work. With both the literal sum no longer closes against the boundary work.
TEST_F(ValidationSmall, LiteralEqs20To22UndercountTheSlipAndDoNotClose) {
  const nlohmann::json& e = runs_.at("paper")["energy"];
  const double slip = e["dissipated"]["tangential"].get<double>();
  const double eq21 = e["tangential_limit_work"].get<double>();
  std::printf("eq. 21 / our tangential dissipation %.3f\n", eq21 / slip);
  EXPECT_GT(eq21 / slip, 0.4);
  EXPECT_LT(eq21 / slip, 0.8);
  const double literal =
      e["normal_loading_work"].get<double>() + eq21 + e["contact_work"]["rolling"].get<double>() +
      e["contact_work"]["twisting"].get<double>() + e["damped"]["normal"].get<double>() +
      e["damped"]["tangential"].get<double>();
  const double w_in = e["work_in"].get<double>();
  std::printf("eqs. 20-22 / W_in %.3f\n", literal / w_in);
  EXPECT_LT(literal / w_in, 0.95);
  const nlohmann::json& split = runs_.at("paper")["energy_fraction_eq20_22"];
  EXPECT_GT(split["normal"].get<double>(),
            runs_.at("paper")["energy_fraction"]["normal"].get<double>());
}

}  // namespace gransweep::testing
