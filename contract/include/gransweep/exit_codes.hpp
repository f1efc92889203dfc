// The exit codes of the programs, written once. dem-run's are also what dem-sweep reads back
// from a worker to decide whether a failed job is retried (a deterministic failure, invalid
// input or numerical, is not). The README's tables of exit codes describe these.
#pragma once

#include <sysexits.h>

namespace gransweep::exit_code {

constexpr int kDone = 0;
constexpr int kOther = 1;             // anything else: I/O, a damaged database, a bug
constexpr int kInvalidInput = 2;      // bad input, named by its JSON pointer or option
constexpr int kNumericalFailure = 3;  // dem-run: the run went unstable (step, particle, cause)
// dem-sweep run: every job ran or was given up, and some in its scope failed (dem-sweep
// status lists them, dem-sweep retry queues them again), so scripts and CI can tell.
constexpr int kJobsFailed = 4;
// dem-sweep run: the database's file system is full; EX_TEMPFAIL, a failure that goes away
// once space is freed (the jobs are pending again). A literal, as every code here, so the
// Python package reads it off this file (python/CMakeLists.txt).
constexpr int kDiskFull = 75;
static_assert(kDiskFull == EX_TEMPFAIL);
constexpr int kStoppedBySignal = 130;  // dem-sweep run: SIGINT or SIGTERM

// A worker's failure that would recur on a retry.
constexpr bool deterministic_failure(long long code) {
  return code == kInvalidInput || code == kNumericalFailure;
}

}  // namespace gransweep::exit_code
