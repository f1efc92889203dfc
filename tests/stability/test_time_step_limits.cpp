// The stable time step at its limits. The paper's literal rolling stiffness K_r = 1e-2
// N m/rad with physical rotational inertia makes the rolling spring the stiff mode: a
// shear run with the automatic dt is stable and its summary names that mode. For each
// mode that can limit the step, a small gas at 0.9 of the limit runs 1e5 steps with
// bounded energy, and 1.1 of it is refused (exit 2) naming the mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "gransweep/stable_dt.hpp"
#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

TEST(TimeStepLimits, LiteralRollingStiffnessLimitsTheAutomaticStepAndRunsStable) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["contact"]["kr"] = 1e-2;  // N m/rad, paper Table 1 (ktw follows kr)
  scene["numerics"]["rotational_inertia_scale"] = 1;
  scene["loading"]["max_strain"] = 0.03;
  scene["loading"]["steady_from"] = 0.01;
  const CliOutcome o =
      dem_run({write_json(dir / "scene.json", scene).string(), "--out", (dir / "run").string()},
              dir.path());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json s = read_json(dir / "run" / "summary.json");
  const nlohmann::json& ts = s["time_step"];
  std::printf(
      "dt %.4e stable %.4e limiting %s (normal %.3e tangential %.3e twisting %.3e) "
      "balance %.2e sigma_n %.4f max dev %.4f\n",
      s["dt"].get<double>(), ts["stable_dt"].get<double>(),
      ts["limiting_mode"].get<std::string>().c_str(), ts["mode_times"]["normal"].get<double>(),
      ts["mode_times"]["tangential"].get<double>(), ts["mode_times"]["twisting"].get<double>(),
      s["energy_balance_error"].get<double>(), s["sigma_n_rel_error"].get<double>(),
      s["sigma_n_max_rel_deviation"].get<double>());
  // The step is sqrt(I_min / K_r) of the smallest (100 um) sphere, about tenfold below
  // the normal spring's, times the default dt_safety 0.15.
  EXPECT_EQ(ts["limiting_mode"], "rolling");
  const double r = 100e-6, inertia = 0.4 * mass_of(r) * r * r;
  EXPECT_NEAR(ts["stable_dt"].get<double>(), std::sqrt(inertia / 1e-2), 1e-12);
  EXPECT_NEAR(s["dt"].get<double>(), 0.15 * ts["stable_dt"].get<double>(), 1e-20);
  const double ratio = ts["mode_times"]["normal"].get<double>() / ts["stable_dt"].get<double>();
  EXPECT_GT(ratio, 8.0);  // measured 10.2
  EXPECT_LT(ratio, 12.0);
  // Stable: finite everywhere, ledger closed (measured 1.0e-9), sigma_n held (measured
  // -0.67 %, max deviation 0.78 %).
  EXPECT_TRUE(json_all_finite(s));
  EXPECT_EQ(count_non_finite_in_h5(dir / "run" / "series.h5"), 0u);
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-7);
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.02);
  EXPECT_LT(s["sigma_n_max_rel_deviation"].get<double>(), 0.03);
  EXPECT_GT(s["energy"]["dissipated"]["rolling"].get<double>(), 0.0);
}

// A contact law in which `mode` is the stiffest acting spring. No viscous damping, and
// the rotational springs practically uncapped (mu_r = mu_tw = 10), so that a spring
// integrated unstably would pump energy in rather than be cut back to its limit.
struct LimitCase {
  std::string mode;
  ContactParams contact;
  double balance_bound;  // the ledger's accuracy at 0.9 of the limit (measured x2-3)
};

LimitCase limit_case(const std::string& mode) {
  ContactParams c;  // Table 1 (E_r = 2, mu_p = 0.4): rolling limits
  c.damping = 0;
  c.mu_r = c.mu_tw = 10;
  if (mode == "normal" || mode == "tangential") c.mu_r = c.mu_tw = 0;  // rotational springs idle
  if (mode == "tangential") c.ks = 20000;  // 3.5 K_s = 70000 > K_u = 24000 N/m
  if (mode == "twisting") c.ktw = 0.1;
  // A contact lasts 3-4 steps at 0.9 of the normal or tangential limit, so the
  // trapezoid ledger is only roughly right there; a rotational limit leaves the normal
  // spring resolved.
  // Measured balance error: normal 7.9e-2, tangential 3.1e-2, rolling 4.8e-4, twisting
  // 4.5e-5.
  const double bound = mode == "normal"       ? 0.15
                       : mode == "tangential" ? 0.06
                       : mode == "rolling"    ? 1e-3
                                              : 1e-4;
  return {mode, c, bound};
}

// Sixteen spheres (80-120 um) colliding in a small periodic box, with spin.
std::pair<Box, Particles> small_gas() {
  const GasSpec g{.count = 16,
                  .r_min = 80e-6,
                  .r_max = 120e-6,
                  .solid_fraction = 0.25,
                  .speed = 1.0,
                  .spin = 3000.0,
                  .seed = 23};
  return make_gas(g);
}

nlohmann::json free_scene(const Box& box, const Particles& p, const ContactParams& c, double dt,
                          int steps) {
  nlohmann::json particles = nlohmann::json::array();
  for (std::size_t i = 0; i < p.size(); ++i)
    particles.push_back({{"x", {p.x[i][0], p.x[i][1], p.x[i][2]}},
                         {"v", {p.v[i][0], p.v[i][1], p.v[i][2]}},
                         {"w", {p.w[i][0], p.w[i][1], p.w[i][2]}},
                         {"r", p.r[i]}});
  return {{"kind", "free"},
          {"box", {{"size", {box.size[0], box.size[1], box.size[2]}}}},
          {"contact",
           {{"kn", c.kn},
            {"ks", c.ks},
            {"kr", c.kr},
            {"ktw", c.ktw},
            {"er", c.er},
            {"mu_p", c.mu_p},
            {"mu_r", c.mu_r},
            {"mu_tw", c.mu_tw},
            {"damping", c.damping}}},
          {"particles", particles},
          {"time", {{"duration", steps * dt}, {"dt", dt}}}};
}

class StepAtTheLimit : public ::testing::TestWithParam<std::string> {};

// Measured over 1e5 steps: E = kinetic + stored never rose above its start in any mode
// (max (E - E0) / E0 = 0; 1355 to 11237 steps with contacts), and ends at 5-11 % of it.
TEST_P(StepAtTheLimit, NinetyPercentRunsBoundedAndHundredTenPercentIsRefused) {
  ScratchDir dir;
  const LimitCase lc = limit_case(GetParam());
  auto [box, particles] = small_gas();
  const StableStep stable = estimate_stable_step(lc.contact, particles);
  ASSERT_EQ(to_string(stable.limiting_mode), lc.mode);

  const double dt = 0.9 * stable.dt;
  System s(box, particles, lc.contact, SystemConfig{dt, 0.4 * 80e-6, 0.5});
  const double e0 = s.ledger().kinetic() + s.ledger().stored.total();
  double worst = -1;
  std::size_t touching_steps = 0;
  for (int k = 0; k < 100000; ++k) {
    s.step();
    worst = std::max(worst, (s.ledger().kinetic() + s.ledger().stored.total() - e0) / e0);
    touching_steps += s.touching_count() > 0 ? 1 : 0;
  }
  const double left = (s.ledger().kinetic() + s.ledger().stored.total()) / e0;
  std::printf(
      "%s-limited dt %.3e: 1e5 steps, %zu with contacts, max (E - E0)/E0 %.2e, E/E0 at "
      "the end %.3f, balance error %.2e\n",
      lc.mode.c_str(), dt, touching_steps, worst, left, s.ledger().balance_error());
  EXPECT_GT(touching_steps, 1000u);  // it collides
  EXPECT_LT(worst, 1e-6);            // a dissipative gas never gains energy
  EXPECT_GT(left, 0.0);
  EXPECT_LT(s.ledger().balance_error(), lc.balance_bound);

  // The same scene through dem-run: 0.9 of the limit runs, 1.1 is refused.
  const fs::path ok = write_json(dir / "ok.json", free_scene(box, particles, lc.contact, dt, 1000));
  const CliOutcome run = dem_run({ok.string(), "--out", (dir / "ok").string()}, dir.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_json(dir / "ok" / "summary.json")["time_step"]["limiting_mode"], lc.mode);
  const fs::path bad =
      write_json(dir / "bad.json", free_scene(box, particles, lc.contact, 1.1 * stable.dt, 1000));
  const CliOutcome refused = dem_run({bad.string(), "--out", (dir / "bad").string()}, dir.path());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(refused.err.rfind("error: /time/dt: ", 0), 0u) << refused.err;
  EXPECT_NE(refused.err.find("set by the " + lc.mode + " spring"), std::string::npos)
      << refused.err;
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.4g", stable.dt);
  EXPECT_NE(refused.err.find(limit), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "bad" / "summary.json"));
}

INSTANTIATE_TEST_SUITE_P(EachMode, StepAtTheLimit,
                         ::testing::Values("normal", "tangential", "rolling", "twisting"),
                         [](const auto& info) { return info.param; });

// The run's log names the stable step and its limiting mode from the start, so a failed
// or killed run, which writes no summary, still says which spring set dt.
TEST(TimeStepLimits, TheRunLogNamesTheLimitingMode) {
  ScratchDir dir;
  auto [box, particles] = small_gas();
  const ContactParams c = limit_case("rolling").contact;
  const double dt = 0.5 * estimate_stable_step(c, particles).dt;
  const fs::path scene = write_json(dir / "scene.json", free_scene(box, particles, c, dt, 100));
  const CliOutcome o = dem_run({scene.string(), "--out", (dir / "run").string()}, dir.path(),
                               /*quiet=*/false);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.err.find("rolling"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace gransweep::testing
