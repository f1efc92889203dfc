// The job queue operations both executors (local, Slurm) share: the runner's scope,
// claiming pending jobs, and setting a running job's outcome.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gransweep::runner {

class CampaignDb;

// head + "<jobs of the runner's scope>" + tail. The scope is one campaign (?1 > 0) or all
// (?1 = 0); a campaign's jobs include the shared specimen jobs its run jobs depend on.
std::string in_scope(const std::string& head, const std::string& tail = "");

struct ClaimedJob {
  std::string hash, scene_json;
  long long attempt = 0;  // this attempt's number (attempts after the claim)
  bool specimen_job = false;
  std::string depends_on;
};

// One transaction: pending run jobs whose specimen job failed (or was cancelled) fail
// (are cancelled) too; then up to n claimable pending jobs (specimen jobs first; a run
// job once its specimen job is done) become running on `host`, attempts + 1, run_dir
// runs_root/<hash>.
std::vector<ClaimedJob> claim_jobs(CampaignDb& db, long long campaign, long long n,
                                   const std::string& host, const std::filesystem::path& runs_root);

// Sets a running job's state (never touches a job no longer 'running'); undo_claim
// also takes back the claim's attempt.
void mark_job(CampaignDb& db, const std::string& hash, const std::string& state,
              std::optional<long long> exit_code, const std::string& error,
              bool undo_claim = false);

long long job_attempts(CampaignDb& db, const std::string& hash);

// The state after an attempt that ended with exit `code` (-N: killed by signal N) and no
// ingestible result: exit 2 and 3 are deterministic (failed); anything else is retried
// (pending) while attempts < kMaxAttempts.
std::string state_after_failure(long long code, long long attempts);

// An attempt that ended without an ingestible result, as an executor saw it.
struct FailedAttempt {
  std::optional<long long> exit_code;  // as stored in jobs.exit_code; none: the task vanished
  bool killed = false;   // by a signal (or it vanished): dem-run did not end it itself
  bool resumed = false;  // it started from the run directory's checkpoint
  std::string error;     // what the job's error says (the log's tail)
};

// The one outcome policy of every executor (local and Slurm): the partial files go (a
// killed worker cannot remove its own); the checkpoint goes only when dem-run itself
// failed while resuming from it (the checkpoint may be at fault; a signal or a lost node
// says nothing against it), so the retry of a run that saved one resumes from it and
// nothing is lost; the job is pending again unless the failure is deterministic or its
// attempts are used up (state_after_failure).
void record_failed_attempt(CampaignDb& db, const std::string& hash,
                           const std::filesystem::path& run_dir, const FailedAttempt& attempt);

}  // namespace gransweep::runner
