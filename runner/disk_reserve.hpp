// A full file system under the campaign database: SQLite then refuses every write
// (SQLITE_FULL), including the one that would put the runner's jobs back to pending. The
// runner therefore holds a reserve of disk space beside the database (an unlinked,
// preallocated temporary file): on a full disk it stops its workers, frees the reserve,
// re-queues its jobs in that space and exits with kExitDiskFull.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "gransweep/exit_codes.hpp"

namespace gransweep::runner {

// dem-sweep run's exit code when the database's file system is full.
constexpr int kExitDiskFull = exit_code::kDiskFull;

// Space held back: enough for the transaction that re-queues the running jobs.
constexpr std::uintmax_t kDiskReserveBytes = 1 << 20;

class DiskFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DiskReserve {
 public:
  DiskReserve() = default;
  DiskReserve(const DiskReserve&) = delete;
  DiskReserve& operator=(const DiskReserve&) = delete;
  ~DiskReserve() { release(); }
  // Reserves kDiskReserveBytes on the file system of `file`'s directory. Throws DiskFull
  // (naming the file system) when there is no room, std::runtime_error on other errors.
  void hold_beside(const std::string& file);
  // Gives the space back (idempotent).
  void release();

 private:
  int fd_ = -1;
};

// "the file system mounted at /srv (12 kB free of 4 MiB)" for the one holding `path`.
std::string describe_file_system(const std::string& path);

}  // namespace gransweep::runner
