// Run directories <runs>/<job hash>/ as both executors prepare and read them: the scene
// a worker runs, the leftovers of a killed attempt, the tail of its log.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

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
std::string run_scene_text(const std::string& scene_json, bool specimen_job,
                           const std::string& specimen_file);

}  // namespace gransweep::runner
