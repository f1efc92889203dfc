// What `dem-sweep run` tells the user, the same for both executors: the job counts of the
// runner's scope, the progress line with its ETA, the closing line and the exit code.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gransweep::runner {

class CampaignDb;

// Jobs by state in the runner's scope (campaign 0: all), every state present, zeros too;
// with a role ("run" or "specimen"), only the jobs of that role.
using JobCounts = std::map<std::string, long long>;
JobCounts scope_counts(CampaignDb& db, long long campaign, const char* role = nullptr);

// "dem-sweep: finished: 3 done, 1 failed (...)" for the campaigns' jobs, as `status`
// counts them (the shared specimen preparations are said apart), and the exit code that
// goes with it: exit_code::kJobsFailed when a job in the scope failed, else kDone.
std::string finished_line(const JobCounts& runs, const JobCounts& specimens);
int finished_exit_code(const JobCounts& runs, const JobCounts& specimens);

// A job a worker is running, for the ETA: the seconds it has left from its own measured
// steps/s and steps to go (its progress.json; nullopt while that is unknown, e.g. while
// it prepares a specimen), and the seconds it has run.
struct RunningJob {
  std::optional<double> remaining;
  double elapsed = 0;
};

// Seconds until `workers` have run the jobs left (nullopt: not known yet). A running job
// ends after its remaining seconds, or when unknown after mean_job - elapsed (at least 0);
// each of the `pending` jobs takes mean_job seconds on the first worker free.
std::optional<double> campaign_eta(const std::vector<RunningJob>& running, long long pending,
                                   int workers, std::optional<double> mean_job);

// The progress line, at most once a second (and always when final): on a terminal one
// line rewritten in place, elsewhere a new line only when the counts change.
//
// The ETA, given the running jobs: campaign_eta, with the mean wall time of the jobs this
// runner ran to success. Without them (the Slurm executor), the mean time per job
// finished here times the jobs left, counted down from the last finish. "--" until known.
class ProgressDisplay {
 public:
  using Clock = std::chrono::steady_clock;
  ProgressDisplay(bool quiet, std::string running_label);
  // By this runner; seconds: the wall time of a worker that ran it to success.
  void job_finished(std::optional<double> seconds = std::nullopt);
  // Whether update() would show a line now (so callers count only then).
  bool due(bool final) const;
  // The campaigns' jobs (as `status` counts them) and the specimen preparations apart;
  // running and workers: the local executor's workers, for campaign_eta.
  void update(const JobCounts& runs, const JobCounts& specimens, bool final,
              const std::vector<RunningJob>* running = nullptr, int workers = 0);

 private:
  bool quiet_, tty_;
  std::string running_label_;  // "running" or "in Slurm"
  Clock::time_point start_, last_finish_, last_shown_{};
  long long finished_ = 0;
  double timed_seconds_ = 0;  // summed wall times of the jobs run to success here
  long long timed_ = 0;
  std::string last_counts_;
};

}  // namespace gransweep::runner
