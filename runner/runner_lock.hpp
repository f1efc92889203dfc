// One runner per campaign database: an exclusive flock on "<db>.runner.lock", held for
// the runner's lifetime. The kernel drops it when the process dies (SIGKILL included), so
// a stale lock file never blocks a new runner.
#pragma once

#include <string>

namespace gransweep::runner {

class RunnerLock {
 public:
  // Takes the lock or returns false (and the holder's pid in *holder, 0 if unknown).
  // Throws std::runtime_error when the lock file cannot be opened.
  bool acquire(const std::string& db_path, long* holder);
  ~RunnerLock();
  RunnerLock() = default;
  RunnerLock(const RunnerLock&) = delete;
  RunnerLock& operator=(const RunnerLock&) = delete;

  static std::string lock_path(const std::string& db_path) { return db_path + ".runner.lock"; }

 private:
  int fd_ = -1;
};

}  // namespace gransweep::runner
