// dem-run's command line for a job's attempt, built in one place for both executors: the
// local one executes it, the Slurm one writes it into the array's task file, whose script
// runs it as written. The local executor also reads it back (/proc) to recognise its
// orphaned workers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gransweep::runner {

enum class WorkerTask { kRun, kPrepare, kResume };

// "run", "prepare", "resume": the word the Slurm task file and its exit file carry.
const char* task_word(WorkerTask task);

// dem-run's arguments after the program name: a fresh run (or a specimen's preparation) of
// run_dir's scene into run_dir, or the resume of run_dir's checkpoint; quiet, `threads`
// threads (a number, or the Slurm script's placeholder kSlurmThreads).
std::vector<std::string> worker_arguments(WorkerTask task, const std::filesystem::path& run_dir,
                                          const std::string& threads);

// Replaced by the Slurm task script with the task's CPU count.
inline constexpr const char* kSlurmThreads = "@SLURM_CPUS_PER_TASK@";

// The run directory a worker's argument list (program first) names, or "" when it is not
// a dem-run worker's.
std::string worker_run_dir(const std::vector<std::string>& argv);

}  // namespace gransweep::runner
