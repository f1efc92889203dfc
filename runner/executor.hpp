// dem-sweep run: the local executor. Claims pending jobs from the campaign database and
// runs each as a separate dem-run process in its own run directory <db>.runs/<job-hash>/,
// N at a time; ingests what they write (ingest.hpp). Workers never open the database.
//
// Job states and the retry policy:
//   pending -> running (claim: attempts + 1, host, started, then pid once forked)
//   running -> done     worker exit 0 and a readable summary.json (ingested, one transaction)
//   running -> failed   exit 2 (invalid input) or 3 (numerical failure): deterministic, the
//                       same scene fails the same way again, so never retried automatically;
//                       exit 0 with a missing or unreadable summary.json: likewise;
//                       exit 1 (anything else) or killed by a signal: retried automatically
//                       (back to pending) while attempts < 3, failed at the third.
//   failed  -> pending  only by `dem-sweep retry` (attempts reset to 0)
//   running -> pending  the runner is stopped (SIGINT/SIGTERM) or was killed: the claim is
//                       undone (attempts - 1), since the job itself did not fail
//   pending/running -> cancelled  `dem-sweep cancel`; a runner working on the campaign
//                       notices within half a second and SIGTERMs those workers.
// jobs.exit_code is the worker's exit status, or -N when killed by signal N; jobs.error
// the last 20 lines the attempt wrote to <run_dir>/worker.log (stdout and stderr).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "campaign_db.hpp"
#include "runner_lock.hpp"

namespace gransweep::runner {

constexpr int kMaxAttempts = 3;

struct RunOptions {
  std::string db_path;
  long long campaign = 0;  // 0: every campaign of the database
  int workers = 0;         // 0: the usable cores (usable_cores) / threads
  int threads = 0;         // OpenMP threads per worker; 0: the usable cores / workers
  bool follow = false;     // stay up, polling for new pending jobs, until SIGINT/SIGTERM
  bool quiet = false;      // no progress line
  std::string dem_run;     // empty: find_dem_run("")
};

// The dem-run executable: explicit (when not empty), else next to this executable, else
// ../core/dem-run from it (the build tree), else on PATH, else the one this build made.
// Throws std::runtime_error when none exists.
std::string find_dem_run(const std::string& explicit_path);

// Runs the loop. Returns the exit code of dem-sweep run: 0 when nothing is left (pending
// or running; failed jobs are reported but do not change it), 130 when stopped by SIGINT
// or SIGTERM, 1 when another runner holds the database (or another error), 2 for an
// unknown campaign, kExitDiskFull (75) when the database's file system is full (the
// running jobs are pending again; disk_reserve.hpp).
int run_local(const RunOptions& options);

// What both executors start with: the database exists, this process holds its runner
// lock (kept in `lock`), and the --campaign exists. The open database, or nullopt with
// the message printed and *exit_code set (1: another runner; 2: no database/campaign).
std::optional<CampaignDb> open_for_runner(const RunOptions& options, RunnerLock& lock,
                                          int* exit_code);

// From now on SIGINT and SIGTERM only record themselves (without SA_RESTART, so sleeps
// end early) for stop_signal(); SIGPIPE is ignored. Both executors stop on it.
void on_stop_signals();

// The stop signal received since on_stop_signals(), or 0.
int stop_signal();

// dem-sweep retry: failed jobs (of one campaign, or all with 0) back to pending with
// attempts 0. Returns how many.
std::size_t requeue_failed(CampaignDb& db, long long campaign);

// dem-sweep retry --host H: jobs a runner on host H left running (outside Slurm) back to
// pending, their claim undone. Only with no runner holding the lock. Returns how many.
std::size_t requeue_host(CampaignDb& db, long long campaign, const std::string& host);

// dem-sweep cancel: pending and running jobs of the campaign become cancelled. Returns
// how many.
std::size_t cancel_campaign(CampaignDb& db, long long campaign);

// Whether the campaign exists.
bool campaign_exists(CampaignDb& db, long long campaign);

}  // namespace gransweep::runner
