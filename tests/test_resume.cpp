// A shear run killed with SIGKILL and resumed with dem-run --resume ends bitwise
// identical to one that was never interrupted.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

pid_t spawn_dem_run(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(DEM_RUN_PATH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DEM_RUN_PATH, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Wall-clock fields are the only ones allowed to differ.
nlohmann::json comparable(nlohmann::json s) {
  for (const char* key : {"wall_seconds", "particle_steps_per_second"}) s.erase(key);
  return s;
}

TEST(Resume, SigkillThenResumeGivesTheBitwiseSameRun) {
  const fs::path dir = fs::temp_directory_path() / ("gransweep-resume-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const nlohmann::json scene = {
      {"kind", "simple_shear"},
      {"specimen", {{"scale", 0.03}, {"seed", 5}}},
      {"contact", {{"mu_p", 0.4}, {"mu_r", 0.4}}},
      {"loading", {{"shear_velocity", 0.2}, {"max_strain", 0.12}, {"steady_from", 0.04}}},
      {"numerics", {{"rotational_inertia_scale", 100}}},
      {"output",
       {{"every_strain", 0.005},
        {"checkpoint_every_steps", 1500},
        {"final_state", true},
        {"snapshots_at_strain", {0.05, 0.1}}}}};
  std::ofstream(dir / "scene.json") << scene.dump(1);
  const std::string scene_path = (dir / "scene.json").string();

  ASSERT_EQ(wait_exit(spawn_dem_run({scene_path, "--out", (dir / "whole").string(), "--quiet"})),
            0);

  const fs::path cut = dir / "cut";
  const pid_t pid = spawn_dem_run({scene_path, "--out", cut.string(), "--quiet"});
  // Kill it some time after its first checkpoint, mid-way between checkpoints.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(cut / "checkpoint.h5") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(cut / "checkpoint.h5")) << "no checkpoint appeared";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), -SIGKILL);
  ASSERT_FALSE(fs::exists(cut / "summary.json")) << "the run finished before it was killed";

  ASSERT_EQ(wait_exit(spawn_dem_run({"--resume", cut.string(), "--quiet"})), 0);
  const nlohmann::json a = comparable(read_json(dir / "whole/summary.json"));
  const nlohmann::json b = comparable(read_json(cut / "summary.json"));
  EXPECT_EQ(a["final_particles"], b["final_particles"]);  // 17 digits: equal text = equal bits
  EXPECT_EQ(a, b);
  const std::string diff =
      "h5diff " + (dir / "whole/series.h5").string() + " " + (cut / "series.h5").string();
  EXPECT_EQ(std::system(diff.c_str()), 0);
  EXPECT_FALSE(fs::exists(cut / "checkpoint.h5"));
}

}  // namespace
