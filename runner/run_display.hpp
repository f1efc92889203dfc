// What `dem-sweep run` tells the user, the same for both executors: the job counts of the
// runner's scope, the progress line with its ETA, the closing line and the exit code.
#pragma once

#include <chrono>
#include <map>
#include <string>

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

// The progress line, at most once a second (and always when final): on a terminal one
// line rewritten in place, elsewhere a new line only when the counts change.
//
// The ETA is the mean time per job finished by this runner, times the jobs left, counted
// down from the last finish: it falls steadily between finishes instead of growing while
// jobs run (elapsed / finished x left did), and is "--" until a job has finished here.
class ProgressDisplay {
 public:
  using Clock = std::chrono::steady_clock;
  ProgressDisplay(bool quiet, std::string running_label);
  void job_finished();  // by this runner
  // Whether update() would show a line now (so callers count only then).
  bool due(bool final) const;
  // The campaigns' jobs (as `status` counts them) and the specimen preparations apart.
  void update(const JobCounts& runs, const JobCounts& specimens, bool final);

 private:
  bool quiet_, tty_;
  std::string running_label_;  // "running" or "in Slurm"
  Clock::time_point start_, last_finish_, last_shown_{};
  long long finished_ = 0;
  std::string last_counts_;
};

}  // namespace gransweep::runner
