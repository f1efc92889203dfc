// A hard case killed mid-run and resumed: the 50-cycle cyclic run (test_cyclic_long.cpp),
// SIGKILLed between two checkpoints and continued with dem-run --resume, ends with
// bitwise the same summary statistics, final state and series as the run never
// interrupted. Uses the process helpers of tests/test_resume.cpp (dem_run_process.hpp).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "gransweep/state_file.hpp"
#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

TEST(ResumeHard, LongCyclicRunKilledAndResumedIsBitwiseTheUninterruptedOne) {
  ScratchDir dir;
  nlohmann::json scene = long_cyclic_scene();
  scene["output"]["checkpoint_every_steps"] = 4000;  // of 38480 shear steps
  scene["output"]["final_state"] = true;
  const std::string scene_path = write_json(dir / "scene.json", scene).string();

  ASSERT_EQ(wait_exit(spawn_dem_run({scene_path, "--out", (dir / "whole").string(), "--quiet"})),
            0);

  const fs::path cut = dir / "cut";
  // 100 ms: past the first checkpoint, short of the next.
  ASSERT_EQ(kill_after_first_checkpoint(scene_path, cut, std::chrono::milliseconds(100)), -SIGKILL)
      << "no checkpoint appeared, or the run ended before the kill";
  ASSERT_FALSE(fs::exists(cut / "summary.json")) << "the run finished before it was killed";
  const double resumed_from = read_checkpoint((cut / "checkpoint.h5").string()).meta["step"];
  std::printf("killed after the checkpoint of shear step %.0f of 38480\n", resumed_from);
  EXPECT_GE(resumed_from, 4000);
  EXPECT_LT(resumed_from, 38480);

  ASSERT_EQ(wait_exit(spawn_dem_run({"--resume", cut.string(), "--quiet"})), 0);
  const nlohmann::json a = comparable(read_json(dir / "whole" / "summary.json"));
  const nlohmann::json b = comparable(read_json(cut / "summary.json"));
  ASSERT_EQ(a["cycles"].size(), 50u);
  // 17 significant digits: equal text is equal bits.
  EXPECT_EQ(a["final_particles"], b["final_particles"]);
  EXPECT_EQ(a["energy"], b["energy"]);
  EXPECT_EQ(a["cycles"], b["cycles"]);
  for (const char* key : {"mu_s_mean", "mu_e_mean", "mu_d_mean", "sigma_n_mean",
                          "energy_balance_error", "steps", "neighbor_builds"})
    EXPECT_EQ(a[key], b[key]) << key;
  EXPECT_EQ(a, b);
  const std::string diff =
      "h5diff " + (dir / "whole" / "series.h5").string() + " " + (cut / "series.h5").string();
  EXPECT_EQ(std::system(diff.c_str()), 0);
  EXPECT_FALSE(fs::exists(cut / "checkpoint.h5"));
}

}  // namespace
}  // namespace gransweep::testing
