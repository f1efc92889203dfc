// Violent impacts stop the run cleanly: an overlap beyond numerics.max_overlap exits 3
// with a message naming the step, the two particles and the overlap, at the step the
// kinematics predict, and nothing non-finite is left in the run directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "gransweep/state_file.hpp"
#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

struct Failure {
  long step = -1;
  int i = -1, j = -1;
  double overlap = 0;  // / smaller radius
};

// "numerical failure: step N: particles I and J overlap by X of the smaller radius,
// beyond numerics.max_overlap = M ..."
Failure parse_failure(const std::string& err) {
  static const std::regex line(
      R"(numerical failure: step (\d+): particles (\d+) and (\d+) overlap by ([0-9.eE+-]+) of )"
      R"(the smaller radius, beyond numerics\.max_overlap = 0\.5)");
  std::smatch m;
  Failure f;
  if (!std::regex_search(err, m, line)) return f;
  f.step = std::stol(m[1]);
  f.i = std::stoi(m[2]);
  f.j = std::stoi(m[3]);
  f.overlap = std::stod(m[4]);
  return f;
}

// No summary, and no NaN or infinity in any HDF5 or JSON file left behind.
void expect_clean_run_directory(const fs::path& dir) {
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".h5") {
      EXPECT_EQ(count_non_finite_in_h5(e.path()), 0u) << e.path();
    } else if (e.path().extension() == ".json") {
      EXPECT_TRUE(json_all_finite(read_json(e.path()))) << e.path();
    }
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left over " << e.path();
  }
}

// A 100 um sphere at 400 m/s onto one at rest, 31 um apart, dt = 1e-9 s. The pair
// touches after 31 / 0.4 = 77.5 steps; on the virgin spring the overlap is
// (v / w) sin(w t), w = sqrt(K_n / m*), and reaches half the radius after
// asin(0.5 r w / v) / w = 125.7 steps (free flight: 125), so the run must stop at step
// ceil(203.2) = 204, where the overlap is 0.50309 r. Measured: step 204, 0.503087.
TEST(ViolentImpact, FreePairStopsAtThePredictedStepNamingParticlesAndOverlap) {
  ScratchDir dir;
  const double r = 100e-6, v = 400.0, gap = 31e-6, dt = 1e-9;
  const nlohmann::json scene = {{"kind", "free"},
                                {"box", {{"size", {2e-3, 2e-3, 2e-3}}}},
                                {"contact", {{"mu_p", 0.4}, {"damping", 0.1}}},
                                {"particles",
                                 {{{"x", {0.8e-3, 1e-3, 1e-3}}, {"v", {v, 0, 0}}, {"r", r}},
                                  {{"x", {0.8e-3 + 2 * r + gap, 1e-3, 1e-3}}, {"r", r}}}},
                                {"time", {{"duration", 1e-6}, {"dt", dt}}}};
  const CliOutcome o =
      dem_run({write_json(dir / "scene.json", scene).string(), "--out", (dir / "run").string()},
              dir.path());
  std::printf("%s", o.err.c_str());
  EXPECT_EQ(o.exit_code, 3);
  const Failure f = parse_failure(o.err);
  ASSERT_GE(f.step, 0) << o.err;
  const double w = std::sqrt(12000.0 / (0.5 * mass_of(r)));
  const double touch = gap / (v * dt);  // steps
  const double predicted = touch + std::asin(0.5 * r * w / v) / w / dt;
  EXPECT_EQ(f.step, static_cast<long>(std::ceil(predicted)));
  EXPECT_EQ(f.i, 0);
  EXPECT_EQ(f.j, 1);
  const double overlap = v / w * std::sin(w * (static_cast<double>(f.step) - touch) * dt) / r;
  EXPECT_NEAR(f.overlap, overlap, 1e-4);  // the message prints 6 digits
  EXPECT_GT(f.overlap, 0.5);
  expect_clean_run_directory(dir / "run");
}

// A shear run whose top platen is driven at 100 m/s (a platen particle moves 0.1 r per
// step) through a consolidated specimen: it stops within a few shear steps, after
// checkpoints were written, naming a platen particle and a free one. The checkpoint and
// the specimen hold no NaN; no summary or series is written.
TEST(ViolentImpact, PlatenDrivenThroughTheLayerStopsAfterCheckpointsWithoutNaN) {
  ScratchDir dir;
  nlohmann::json scene = tiny_shear_scene();
  scene["loading"]["shear_velocity"] = 100.0;
  scene["loading"]["max_strain"] = 0.5;
  scene["output"]["checkpoint_every_steps"] = 3;
  const fs::path run = dir / "run";
  const CliOutcome o =
      dem_run({write_json(dir / "scene.json", scene).string(), "--out", run.string()}, dir.path());
  std::printf("%s", o.err.c_str());
  EXPECT_EQ(o.exit_code, 3);
  const Failure f = parse_failure(o.err);
  ASSERT_GE(f.step, 0) << o.err;
  ASSERT_TRUE(fs::exists(run / "checkpoint.h5"));
  const Checkpoint cp = read_checkpoint((run / "checkpoint.h5").string());
  const Specimen sp = read_specimen((run / "specimen.h5").string());
  const auto shear_steps = cp.meta["step"].get<double>();
  const std::uint64_t prepared_steps = sp.state.step;
  std::printf("checkpoint at shear step %.0f (system step %llu), specimen prepared in %llu\n",
              shear_steps, static_cast<unsigned long long>(cp.state.step),
              static_cast<unsigned long long>(prepared_steps));
  // Measured: stops in shear step 8, two steps after the checkpoint of step 6. The
  // message counts the System's steps, which include the specimen's preparation (13202
  // here, so it says "step 13210"); accept that or the shear step.
  const long prepared = static_cast<long>(prepared_steps);
  const long fail = f.step > prepared ? f.step - prepared : f.step;
  EXPECT_GT(fail, static_cast<long>(shear_steps));
  EXPECT_LE(fail, static_cast<long>(shear_steps) + 3);
  EXPECT_GE(shear_steps, 3);
  EXPECT_LE(fail, 20);
  // Past 0.5 by less than two steps of platen travel (0.1 r each); measured 0.5057.
  EXPECT_GT(f.overlap, 0.5);
  EXPECT_LT(f.overlap, 0.7);
  // One particle of the pair is driven (top platen), the other free.
  ASSERT_LT(std::max(f.i, f.j), static_cast<int>(sp.state.group.size()));
  const int gi = sp.state.group[f.i], gj = sp.state.group[f.j];
  EXPECT_EQ(std::max(gi, gj), static_cast<int>(Group::kTopPlaten));
  EXPECT_EQ(std::min(gi, gj), static_cast<int>(Group::kFree));
  EXPECT_FALSE(fs::exists(run / "series.h5"));
  expect_clean_run_directory(run);
}

}  // namespace
}  // namespace gransweep::testing
