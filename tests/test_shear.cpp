// Simple shear of a small specimen (scale 0.03, about 525 spheres): the ledger closes,
// the friction measures obey their identity, the servo holds sigma_n, friction rises
// with mu_p, cyclic runs report per-cycle statistics, and the output files hold what
// the docs say. The specimen is prepared once and shared through its HDF5 file.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "gransweep/json_schema.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/shear_run.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

nlohmann::json base_scene() {
  return {{"kind", "simple_shear"},
          {"specimen", {{"scale", 0.03}, {"seed", 3}}},
          {"contact", {{"mu_p", 0.4}, {"mu_r", 0.4}}},
          {"loading", {{"normal_stress_kpa", 700}, {"shear_velocity", 0.2}, {"max_strain", 0.25}}},
          {"numerics", {{"rotational_inertia_scale", 100}}},
          {"output", {{"every_strain", 0.005}}}};
}

fs::path work_dir() {
  static const gransweep::testing::ScratchDir dir("shear");  // removed at exit
  return dir.path();
}

nlohmann::json run(const std::string& name, const nlohmann::json& scene_json) {
  const fs::path dir = work_dir() / name;
  const gransweep::Scene scene = gransweep::load_scene_text(scene_json.dump(), work_dir().string());
  return gransweep::run_shear_scene(scene, dir.string(), false);
}

// The specimen, prepared once (its preparation is itself under test here).
const nlohmann::json& base_run() {
  static const nlohmann::json summary = run("base", base_scene());
  return summary;
}

// Dimensions of dataset `path` in HDF5 file `file`; empty if it does not exist.
std::string dataset_dims(const fs::path& file, const std::string& path) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  std::string out;
  if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0) {
    const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    hsize_t dims[8];
    const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
    for (int k = 0; k < rank; ++k) {
      if (k) out += ' ';  // two steps: GCC 12 warns (-Wrestrict) on " " + std::string
      out += std::to_string(dims[k]);
    }
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);
  return out;
}

// The 1-D double dataset `name` of an HDF5 file.
std::vector<double> read_dataset(const fs::path& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> out(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

// The textbook Flyvbjerg-Petersen table, written apart from the code under test: for
// block lengths B = 1, 2, 4, ... the means of the floor(n / B) blocks of B consecutive
// samples from the first, and the standard error sd(block means) / sqrt(blocks).
std::map<std::size_t, double> fp_table(const std::vector<double>& x) {
  std::map<std::size_t, double> sem_of_block;
  for (std::size_t block = 1; x.size() / block >= 2; block *= 2) {
    const std::size_t blocks = x.size() / block;
    std::vector<double> means(blocks, 0.0);
    for (std::size_t i = 0; i < blocks * block; ++i) means[i / block] += x[i] / double(block);
    double mean = 0, ss = 0;
    for (double m : means) mean += m / double(blocks);
    for (double m : means) ss += (m - mean) * (m - mean);
    sem_of_block[block] = std::sqrt(ss / double(blocks - 1) / double(blocks));
  }
  return sem_of_block;
}

nlohmann::json with_specimen(nlohmann::json scene) {
  base_run();
  scene["specimen"]["file"] = (work_dir() / "base" / "specimen.h5").string();
  return scene;
}

TEST(SimpleShear, MonotonicRunClosesTheLedgerAndHoldsSigmaN) {
  const nlohmann::json& s = base_run();
  std::printf(
      "particles %d steps %d mu_s %.3f mu_e %.3f mu_d %.3f mu_stored %.3f consistency %.2e "
      "balance %.2e sigma_n error %.3f I %.2e\n",
      s["particles"].get<int>(), s["steps"].get<int>(), s["mu_s_mean"].get<double>(),
      s["mu_e_mean"].get<double>(), s["mu_d_mean"].get<double>(), s["mu_stored_mean"].get<double>(),
      s["mu_consistency"].get<double>(), s["energy_balance_error"].get<double>(),
      s["sigma_n_rel_error"].get<double>(), s["inertial_number"].get<double>());
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-3);
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), 0.01);
  EXPECT_GT(s["mu_s_mean"].get<double>(), 0.2);
  EXPECT_LT(s["mu_s_mean"].get<double>(), 0.9);
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.05);
  EXPECT_LT(s["sigma_n_max_rel_deviation"].get<double>(), 0.05);
  EXPECT_LT(s["inertial_number"].get<double>(), 5e-3);
  // mu_e + mu_stored = mu_s + mu_d, term by term from the means.
  const double lhs = s["mu_e_mean"].get<double>() + s["mu_stored_mean"].get<double>();
  const double rhs = s["mu_s_mean"].get<double>() + s["mu_d_mean"].get<double>();
  EXPECT_NEAR(lhs, rhs, 0.01);
  double fractions = 0;
  for (const auto& [mode, f] : s["energy_fraction"].items()) fractions += f.get<double>();
  EXPECT_NEAR(fractions, 1.0, 1e-9);
  // Every field is documented in the summary schema.
  std::ifstream in(fs::path(GRANSWEEP_SOURCE_DIR) / "schemas/summary.schema.json");
  const std::string schema((std::istreambuf_iterator<char>(in)), {});
  const auto errors = gransweep::validate_against_schema(s, schema.c_str());
  EXPECT_TRUE(errors.empty()) << errors.front();
  const nlohmann::json doc = nlohmann::json::parse(schema);
  for (const auto& [key, value] : s.items())
    EXPECT_TRUE(doc["properties"].contains(key)) << "summary field " << key << " is undocumented";
}

// Hertz-Mindlin end to end: the specimen is prepared and sheared with hertz and mindlin
// (the preparation identity holds the models), under the servo's Hertz stiffness rule and
// the Hertz stable step (docs/physics.md, section 4). E = 2 GPa gives overlaps near those of
// the base run's K_n = 12000 N/m at 700 kPa. Measured (2026-12-18): balance 6.7e-6, sigma_n
// mean error 2.8 %, largest deviation 4.4 %, mu_s 0.84 against the base run's 0.80.
TEST(SimpleShear, HertzMindlinRunClosesTheLedgerAndHoldsSigmaN) {
  nlohmann::json scene = base_scene();
  scene["contact"]["normal"] = "hertz";
  scene["contact"]["tangential"] = "mindlin";
  scene["contact"]["youngs_modulus"] = 2e9;
  scene["contact"]["poisson_ratio"] = 0.25;
  const nlohmann::json s = run("hertz-mindlin", scene);
  std::printf(
      "hertz/mindlin: steps %d dt %.3e mu_s %.3f (base %.3f) balance %.2e sigma_n error %.3f "
      "max %.3f\n",
      s["steps"].get<int>(), s["dt"].get<double>(), s["mu_s_mean"].get<double>(),
      base_run()["mu_s_mean"].get<double>(), s["energy_balance_error"].get<double>(),
      s["sigma_n_rel_error"].get<double>(), s["sigma_n_max_rel_deviation"].get<double>());
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-4);
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), 0.01);
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.05);
  EXPECT_LT(s["sigma_n_max_rel_deviation"].get<double>(), 0.1);
  EXPECT_LT(s["inertial_number"].get<double>(), 5e-3);
  // Friction is a property of mu_p, mu_r and the packing, not of the spring law: the same
  // specimen size and seed give a slip friction close to the walton_braun run's.
  EXPECT_NEAR(s["mu_s_mean"].get<double>(), base_run()["mu_s_mean"].get<double>(), 0.15);
}

// The summary's error estimates, redone from series.h5 by the table above: the same sem
// at the reported block length, the block length the documented rule picks from that
// table (the first with 4+ blocks and B^3 > 2 n (sem_B / sem_1)^4, else the longest with
// 4+ blocks), and neff = std^2 / sem^2.
TEST(SimpleShear, SummarySemsAgreeWithABlockingRecomputationFromTheSeries) {
  const nlohmann::json& s = base_run();
  const std::size_t n = s["steady_samples"].get<std::size_t>();
  ASSERT_GE(n, 16u);
  for (const char* m : {"mu_s", "mu_e", "mu_d", "mu_stored"}) {
    const auto all = read_dataset(work_dir() / "base" / "series.h5", m);
    ASSERT_GE(all.size(), n);
    const std::vector<double> x(all.end() - static_cast<long>(n), all.end());
    const auto table = fp_table(x);
    double mean = 0, ss = 0;
    for (double v : x) mean += v / double(n);
    for (double v : x) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / double(n - 1));
    std::size_t pick = 0, longest = 0;
    for (const auto& [block, sem] : table) {
      if (n / block < 4) continue;
      longest = block;
      const double r = sem / table.at(1);
      if (!pick && double(block * block * block) > 2.0 * double(n) * r * r * r * r) pick = block;
    }
    const std::size_t block = s[std::string(m) + "_sem_block"].get<std::size_t>();
    const double sem = s[std::string(m) + "_sem"].get<double>();
    std::printf("%-9s n %zu sd %.4f sem %.4f (block %zu, plateau %d) neff %.1f std/sqrt(n) %.4f\n",
                m, n, sd, sem, block, s[std::string(m) + "_sem_plateau"].get<bool>(),
                s[std::string(m) + "_neff"].get<double>(), sd / std::sqrt(double(n)));
    EXPECT_EQ(block, pick ? pick : longest) << m;
    EXPECT_EQ(s[std::string(m) + "_sem_plateau"].get<bool>(), pick != 0) << m;
    EXPECT_NEAR(sem, table.at(block), 1e-12 * sem) << m;
    EXPECT_NEAR(s[std::string(m) + "_std"].get<double>(), sd, 1e-12 * sd) << m;
    EXPECT_NEAR(s[std::string(m) + "_neff"].get<double>(), sd * sd / (sem * sem), 1e-9 * n) << m;
  }
  // The window warning is there exactly when the window starts before the detected start.
  ASSERT_TRUE(s.contains("steady_from_detected"));
  const bool early = s["steady_window"][0].get<double>() < s["steady_from_detected"].get<double>();
  bool warned = false;
  for (const auto& w : s["warnings"])
    warned |= w.get<std::string>().rfind("steady_window: ", 0) == 0;
  EXPECT_EQ(warned, early);
  EXPECT_EQ(s["window_before_steady_state"].get<bool>(), early);
}

// At high inertial number the layer dilates through the window and its platen contacts
// come and go with the stress, so a proportional servo holds sigma_n only on a weighted
// average and the plain window mean runs high; the integral action brings it back to
// the target. Stiff contacts (kappa ~ 900) keep the fast run stable.
TEST(SimpleShear, IntegralServoHoldsSigmaNAtHighInertialNumber) {
  nlohmann::json scene = base_scene();
  scene["specimen"]["seed"] = 5;
  scene["specimen"]["preparation"] = {{"kinetic_ratio", 1e-3}};  // stiff contacts settle slowly
  scene["contact"] = {{"kn", 12000}, {"ks", 2400}, {"mu_p", 0.4}, {"mu_r", 0.0}};
  scene["loading"] = {{"normal_stress_kpa", 50},
                      {"shear_velocity", 4.0},
                      {"max_strain", 0.6},
                      {"steady_from", 0.3}};
  scene["numerics"]["servo_gain"] = 4.5;
  const nlohmann::json p = run("servo-p", scene);
  scene["specimen"]["file"] = (work_dir() / "servo-p" / "specimen.h5").string();
  scene["numerics"]["servo_integral"] = 1.0;
  const nlohmann::json pi = run("servo-pi", scene);
  const double e_p = p["sigma_n_rel_error"].get<double>(),
               e_pi = pi["sigma_n_rel_error"].get<double>();
  std::printf("I %.3f: window sigma_n error %.4f proportional, %.4f with integral action\n",
              pi["inertial_number"].get<double>(), e_p, e_pi);
  EXPECT_GT(pi["inertial_number"].get<double>(), 0.05);
  EXPECT_GT(e_p, 0.02);  // the lag this test is about is there without integral action
  EXPECT_LT(std::abs(e_pi), 0.01);
  EXPECT_LT(pi["energy_balance_error"].get<double>(), 1e-2);
}

TEST(SimpleShear, FrictionlessParticlesGiveLowerSlipFriction) {
  nlohmann::json scene = with_specimen(base_scene());
  scene["contact"]["mu_p"] = 0.0;
  const nlohmann::json s = run("mu0", scene);
  const double mu0 = s["mu_s_mean"].get<double>(), mu4 = base_run()["mu_s_mean"].get<double>();
  std::printf("mu_s at mu_p = 0: %.3f, at mu_p = 0.4: %.3f\n", mu0, mu4);
  EXPECT_LT(mu0, mu4 - 0.1);
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-3);
  EXPECT_NEAR(s["energy_fraction"]["tangential"].get<double>(), 0.0, 1e-12);
}

TEST(SimpleShear, ShearingTheSavedSpecimenReproducesTheRunBitwise) {
  const nlohmann::json s = run("reuse", with_specimen(base_scene()));
  for (const char* key : {"mu_s_mean", "mu_e_mean", "mu_d_mean", "energy_balance_error", "steps"})
    EXPECT_EQ(s[key], base_run()[key]) << key;
  EXPECT_EQ(s["energy"], base_run()["energy"]);
}

TEST(SimpleShear, CyclicRunReportsEachCycleWithABoundedLedger) {
  nlohmann::json scene = with_specimen(base_scene());
  scene["loading"] = {{"normal_stress_kpa", 700},
                      {"shear_velocity", 0.2},
                      {"mode", "cyclic"},
                      {"strain_amplitude", 0.02},
                      {"cycles", 3}};
  const nlohmann::json s = run("cyclic", scene);
  ASSERT_EQ(s["cycles"].size(), 3u);
  EXPECT_FALSE(s.contains("steady_from_detected"));  // periodic by design: no detection
  for (const auto& c : s["cycles"]) {
    EXPECT_GT(c["dissipated"].get<double>(), 0.0);
    EXPECT_GT(c["mu_s_abs_mean"].get<double>(), 0.0);
  }
  EXPECT_LT(s["energy_balance_error"].get<double>(), 1e-3);
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), 0.01);
  EXPECT_LT(std::abs(s["sigma_n_rel_error"].get<double>()), 0.05);
}

TEST(SimpleShear, SeriesAndSnapshotsOpenWithH5dump) {
  nlohmann::json scene = with_specimen(base_scene());
  scene["loading"]["max_strain"] = 0.02;
  scene["loading"]["steady_from"] = 0.005;
  scene["output"]["snapshots_at_strain"] = {0.0, 0.02};
  run("files", scene);
  const fs::path dir = work_dir() / "files";
  const std::string dump = (dir / "dump.txt").string();
  ASSERT_EQ(std::system(("h5dump -H " + (dir / "series.h5").string() + " > " + dump).c_str()), 0);
  std::ifstream in(dump);
  const std::string header((std::istreambuf_iterator<char>(in)), {});
  for (const char* name : {"strain", "height", "tau", "sigma_n", "mu_s", "mu_e", "mu_d",
                           "mu_stored", "work_in", "kinetic", "dissipated_tangential",
                           "damped_normal", "coordination", "sliding_fraction", "inertial_number"})
    EXPECT_NE(header.find("DATASET \"" + std::string(name) + "\""), std::string::npos) << name;
  EXPECT_NE(header.find("ATTRIBUTE \"units\""), std::string::npos);
  ASSERT_EQ(std::system(("h5dump -H " + (dir / "snapshot_001.h5").string() + " > " + dump).c_str()),
            0);
  std::ifstream in2(dump);
  const std::string snap((std::istreambuf_iterator<char>(in2)), {});
  for (const char* name : {"positions", "radius", "velocities", "stress", "sigma_max"})
    EXPECT_NE(snap.find("DATASET \"" + std::string(name) + "\""), std::string::npos) << name;
  EXPECT_TRUE(fs::exists(dir / "snapshot_001.xmf"));
  // What ParaView's XDMF reader follows: every HDF DataItem of the temporal collection
  // names a dataset that exists in its file with the stated dimensions.
  std::ifstream xin(dir / "snapshots.xmf");
  std::stringstream xmf;
  xmf << xin.rdbuf();
  const std::string text = xmf.str();
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):(/[^<]+)<");
  int items = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator();
       ++it, ++items) {
    const std::smatch& m = *it;
    EXPECT_EQ(dataset_dims(dir / m[2].str(), m[3].str()), m[1].str()) << m[0].str();
  }
  EXPECT_GE(items, 2 * 6);  // two snapshots, ids + positions + attributes each
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.h5"));  // removed once the run completed
}

}  // namespace
