// dem-run --continue: a finished (or interrupted) shear run goes on to more strain or more
// cycles, and ends bitwise as one run to the new end: summary, series, snapshots, final
// state. Bad requests exit 2 naming the option and leave the run directory as it was.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dem_run_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

using gransweep::testing::comparable;
using gransweep::testing::kill_after_first_checkpoint;
using gransweep::testing::read_json;
using gransweep::testing::spawn_dem_run;
using gransweep::testing::wait_exit;

nlohmann::json shear_scene(const nlohmann::json& loading,
                           const nlohmann::json& snapshots = {0.0, 0.01, 0.03}) {
  nlohmann::json scene = {{"kind", "simple_shear"},
                          {"specimen", {{"scale", 0.02}, {"seed", 3}}},
                          {"contact", {{"mu_p", 0.4}, {"mu_r", 0.2}}},
                          {"loading", loading},
                          {"numerics", {{"rotational_inertia_scale", 100}}},
                          {"output",
                           {{"every_strain", 0.004},
                            {"checkpoint_every_steps", 400},
                            {"final_state", true},
                            {"snapshots_at_strain", snapshots}}}};
  scene["loading"]["shear_velocity"] = 0.25;
  return scene;
}

fs::path write_scene(const fs::path& dir, const std::string& name, const nlohmann::json& scene) {
  const fs::path path = dir / (name + ".json");
  std::ofstream(path) << scene.dump(1);
  return path;
}

int dem_run(const std::vector<std::string>& args, const fs::path& log = {}) {
  return wait_exit(spawn_dem_run(args, log.string()));
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool same_h5(const fs::path& a, const fs::path& b) {
  return std::system(("h5diff -q " + a.string() + " " + b.string()).c_str()) == 0;
}

// Everything a run writes, compared: summary (but its wall clock), series, snapshots,
// the continue state, and the scene as run.
void expect_same_run(const fs::path& whole, const fs::path& continued) {
  const nlohmann::json a = comparable(read_json(whole / "summary.json"));
  const nlohmann::json b = comparable(read_json(continued / "summary.json"));
  EXPECT_EQ(a["final_particles"], b["final_particles"]);  // 17 digits: equal text = equal bits
  EXPECT_EQ(a["mu_s_mean"], b["mu_s_mean"]);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(same_h5(whole / "series.h5", continued / "series.h5"));
  EXPECT_TRUE(same_h5(whole / "continue.h5", continued / "continue.h5"));
  for (const char* snap : {"snapshot_000.h5", "snapshot_001.h5", "snapshot_002.h5"})
    EXPECT_TRUE(same_h5(whole / snap, continued / snap)) << snap;
  EXPECT_EQ(read_json(whole / "scene.json"), read_json(continued / "scene.json"));
  EXPECT_FALSE(fs::exists(continued / "checkpoint.h5"));
}

TEST(Continue, MonotonicRunGoesOnBitwiseAsOneLongerRun) {
  const gransweep::testing::ScratchDir scratch("continue");
  const fs::path& dir = scratch.path();
  const fs::path long_scene =
      write_scene(dir, "long", shear_scene({{"max_strain", 0.06}, {"steady_from", 0.02}}));
  const fs::path short_scene =
      write_scene(dir, "short", shear_scene({{"max_strain", 0.03}, {"steady_from", 0.02}}));
  ASSERT_EQ(dem_run({long_scene.string(), "--out", (dir / "whole").string(), "--quiet"}), 0);

  // Finished at 0.03, then on to 0.06.
  const fs::path part = dir / "part";
  ASSERT_EQ(dem_run({short_scene.string(), "--out", part.string(), "--quiet"}), 0);
  const double short_mu = read_json(part / "summary.json")["mu_s_mean"];
  ASSERT_TRUE(fs::exists(part / "continue.h5"));
  ASSERT_EQ(dem_run({"--continue", part.string(), "--to-strain", "0.06", "--quiet"}), 0);
  expect_same_run(dir / "whole", part);
  // The summary is over the new window (0.02-0.06), not the old one (0.02-0.03).
  EXPECT_NE(read_json(part / "summary.json")["mu_s_mean"].get<double>(), short_mu);

  // Interrupted on its way to 0.03, then continued to 0.06.
  const fs::path cut = dir / "cut";
  ASSERT_EQ(kill_after_first_checkpoint(short_scene.string(), cut, std::chrono::milliseconds(50)),
            -SIGKILL)
      << "no checkpoint appeared, or the run ended before the kill";
  ASSERT_EQ(dem_run({"--continue", cut.string(), "--to-strain", "0.06", "--quiet"}), 0);
  expect_same_run(dir / "whole", cut);
}

TEST(Continue, CyclicRunGoesOnToMoreCycles) {
  const gransweep::testing::ScratchDir scratch("continue-cyclic");
  const fs::path& dir = scratch.path();
  auto loading = [](int cycles) {
    return nlohmann::json{{"mode", "cyclic"}, {"strain_amplitude", 0.004}, {"cycles", cycles}};
  };
  const nlohmann::json snapshots = {0.0, 0.01, 0.016};  // one cycle travels 0.016
  const nlohmann::json two = shear_scene(loading(2), snapshots),
                       one = shear_scene(loading(1), snapshots);
  ASSERT_EQ(dem_run({write_scene(dir, "two", two).string(), "--out", (dir / "whole").string(),
                     "--quiet"}),
            0);
  const fs::path part = dir / "part";
  ASSERT_EQ(dem_run({write_scene(dir, "one", one).string(), "--out", part.string(), "--quiet"}), 0);
  ASSERT_EQ(dem_run({"--continue", part.string(), "--to-cycles", "2", "--quiet"}), 0);
  expect_same_run(dir / "whole", part);
}

TEST(Continue, BadRequestsExit2NamingTheOptionAndChangeNothing) {
  const gransweep::testing::ScratchDir scratch("continue-bad");
  const fs::path& dir = scratch.path();
  const fs::path run = dir / "run";
  ASSERT_EQ(dem_run({write_scene(dir, "s",
                                 shear_scene({{"max_strain", 0.01}, {"steady_from", 0.005}}, {0.0}))
                         .string(),
                     "--out", run.string(), "--quiet"}),
            0);
  const std::string summary = text_of(run / "summary.json"), scene = text_of(run / "scene.json");
  const fs::path log = dir / "err.txt";
  auto expect_refused = [&](const std::vector<std::string>& args, const std::string& named) {
    EXPECT_EQ(dem_run(args, log), 2) << text_of(log);
    EXPECT_NE(text_of(log).find(named), std::string::npos) << text_of(log);
    EXPECT_EQ(text_of(run / "summary.json"), summary);
    EXPECT_EQ(text_of(run / "scene.json"), scene);
    EXPECT_FALSE(fs::exists(run / "checkpoint.h5"));
  };
  expect_refused({"--continue", run.string(), "--to-strain", "0.01"}, "--to-strain: 0.01 must");
  expect_refused({"--continue", run.string(), "--to-strain", "0.005"},
                 "above the run's max_strain");
  expect_refused({"--continue", run.string(), "--to-cycles", "3"}, "give --to-strain");
  expect_refused({"--continue", run.string()}, "--to-strain S");
  expect_refused({"--continue", (dir / "nowhere").string(), "--to-strain", "1"}, "holds no");
  fs::remove(run / "continue.h5");
  expect_refused({"--continue", run.string(), "--to-strain", "0.02"}, "nothing to go on from");
}

}  // namespace
