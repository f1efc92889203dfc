// Running dem-run as a child process, for tests that kill, resume or read its exit code
// (test_resume.cpp, tests/stability). Needs DEM_RUN_PATH defined by the build.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace gransweep::testing {

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Starts dem-run with args; its stderr goes to stderr_path when one is given.
inline pid_t spawn_dem_run(const std::vector<std::string>& args,
                           const std::string& stderr_path = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!stderr_path.empty()) {
      const int fd = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) _exit(126);
      dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    std::vector<char*> argv{const_cast<char*>(DEM_RUN_PATH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DEM_RUN_PATH, argv.data());
    _exit(127);
  }
  return pid;
}

// The exit code, or minus the signal that ended the process.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Polls for path to exist (a checkpoint, say); false after timeout.
inline bool wait_for_file(const std::filesystem::path& path, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!std::filesystem::exists(path) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return std::filesystem::exists(path);
}

// Starts `dem-run scene --out out --quiet` and SIGKILLs it `after` its first checkpoint
// appeared (mid-way between checkpoints). Returns the run's exit status (-SIGKILL when
// killed as meant), or 0 if no checkpoint appeared within two minutes.
inline int kill_after_first_checkpoint(const std::string& scene, const std::filesystem::path& out,
                                       std::chrono::milliseconds after) {
  const pid_t pid = spawn_dem_run({scene, "--out", out.string(), "--quiet"});
  if (!wait_for_file(out / "checkpoint.h5", std::chrono::seconds(120))) {
    kill(pid, SIGKILL);
    wait_exit(pid);
    return 0;
  }
  std::this_thread::sleep_for(after);
  kill(pid, SIGKILL);
  return wait_exit(pid);
}

// A summary without the wall-clock fields, the only ones a resumed run may change.
inline nlohmann::json comparable(nlohmann::json s) {
  for (const char* key : {"wall_seconds", "particle_steps_per_second"}) s.erase(key);
  return s;
}

}  // namespace gransweep::testing
