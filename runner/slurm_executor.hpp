// dem-sweep run --executor slurm: the pending jobs go to a Slurm cluster as job arrays,
// one dem-run per array task, each in its run directory <runs>/<job hash>/ exactly as
// the local executor makes it. The runs directory must be on a filesystem the nodes
// share; the database stays on the runner's local disk and only the runner opens it.
//
// One runner loop:
//   reconcile  every running job with a Slurm id: the task's exit file
//              (<run_dir>/slurm-exit, written by the array script when dem-run ends)
//              decides, as the local executor's exit status does (0: ingest; 2, 3:
//              failed; else retried while attempts < 3). A task squeue no longer lists,
//              or lists as ended, without an exit file, vanished: retried likewise.
//              squeue, not sacct: accounting may be absent; the run directory and the
//              database are the source of truth.
//   submit     claimable pending jobs are claimed, their run directories prepared, and
//              sent in arrays of at most MaxArraySize tasks (scontrol show config),
//              `sbatch --parsable --array=0-N[%K]`. Before sbatch a job's slurm_job is
//              "submitting:<tag>_<i>" and the array is named gransweep-<tag>, so a
//              runner killed between sbatch and the database update finds its array by
//              name (squeue -n) and adopts it instead of submitting it twice.
//   wait       --poll seconds (2), or until SIGINT/SIGTERM.
// The runner stops when nothing of its scope is pending or running (or on a signal: the
// tasks go on in Slurm, and the next `run --executor slurm` adopts them).
#pragma once

#include <string>
#include <vector>

#include "executor.hpp"

namespace gransweep::runner {

class CampaignDb;

struct SlurmOptions {
  std::string partition;                 // --partition for sbatch (empty: the default)
  std::vector<std::string> sbatch_opts;  // extra sbatch options, each one argument
  int throttle = 0;                      // %K: at most K tasks of an array at once (0: no limit)
  long long max_array = 0;               // tasks per array (0: MaxArraySize of the cluster)
  double poll_seconds = 2;
  std::string runs_dir;  // the shared runs directory (empty: <db>.runs)
};

// Returns the exit code of dem-sweep run (as run_local: 0, 130, 1, 2).
int run_slurm(const RunOptions& options, const SlurmOptions& slurm);

// The Slurm task ids ("123_4") of the running jobs of a campaign (0: all campaigns).
std::vector<std::string> slurm_ids_of_running(CampaignDb& db, long long campaign);

// scancel of the given task ids; the error text when it failed (empty when it worked).
std::string slurm_cancel(const std::vector<std::string>& ids);

// squeue's state of each task id it lists (pending arrays expanded), e.g. "123_4" ->
// "RUNNING". ok = false when squeue could not be asked.
struct SlurmStates {
  bool ok = false;
  std::vector<std::pair<std::string, std::string>> states;
};
SlurmStates slurm_states(const std::vector<std::string>& array_ids_or_names, bool by_name = false);

}  // namespace gransweep::runner
