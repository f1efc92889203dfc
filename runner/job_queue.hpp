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

}  // namespace gransweep::runner
