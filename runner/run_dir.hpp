// Run directories <runs>/<job hash>/ as both executors prepare and read them: the scene
// a worker runs, the leftovers of a killed attempt, the tail of its log.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "ingest.hpp"
#include "job_queue.hpp"

namespace gransweep::runner {

// 64 lower-case hex digits: a job hash, safe as a path component.
bool is_job_hash(const std::string& h);

// "killed by SIGXFSZ (File size limit exceeded)": the first line of a killed job's error.
std::string killed_by(int sig);

// Removes the temporary files of atomic writes (name.tmp, name.tmp.PID) an attempt that
// was killed left behind. Only while no worker of the job runs.
void remove_partial_files(const std::filesystem::path& run_dir);

// The last `lines` lines of worker.log written by the latest attempt (after its header
// line "=== dem-sweep: attempt ...").
std::string log_tail(const std::filesystem::path& log, std::size_t lines = 20);

// The scene a worker runs: the job's scene, and for shear scenes a checkpoint at least
// every minute unless the scene asks for another cadence than the default (10 min). A
// specimen job's scene is run as it is; a run job with a specimen job gets that job's
// specimen.h5 as its specimen.file (specimen_file, absolute).
nlohmann::json run_scene(const std::string& scene_json, bool specimen_job,
                         const std::string& specimen_file);

// What a claimed job's run directory is used for, after checking it against the job.
struct RunDirPlan {
  enum Kind { kFailed, kIngest, kResume, kFresh };
  Kind kind = kFailed;
  std::filesystem::path dir;  // runs_root/<hash>
  std::string error;          // kFailed: why the job fails
  RunSummary summary;         // kIngest: the result already there
};

// Prepares runs_root/<hash> for a claimed job. Refuses a hash (or depends_on) that is not
// 64 hex digits, since it becomes a path, and a run directory that is a symlink. Removes
// the temporary files of a killed attempt. A summary.json (of this code version) or a
// checkpoint.h5 already there is used only if the directory's scene.json is this job's
// scene: the runner died after its worker finished, or mid-run. Anything else there is
// stale (another scene, another version, unreadable): it is removed and the job's
// scene.json written for a fresh start.
RunDirPlan plan_run_dir(const std::filesystem::path& runs_root, const ClaimedJob& job);

}  // namespace gransweep::runner
