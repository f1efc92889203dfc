// Which files of a job's run directory dem-sweep serve may show. A run directory is
// written by worker processes and may hold anything (symlinks out of it, FIFOs, devices),
// so a file is served only if the run directory is the runner's own <db>.runs/<hash>
// (no symlink on the way) and the file is a regular file directly inside it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run_dir.hpp"  // is_job_hash

namespace gransweep::runner {

// A file name the dashboard serves: [A-Za-z0-9._-], 1 to 128 characters, not starting
// with '.', so never "..", a path or a hidden file.
bool is_servable_name(const std::string& name);

// The job's run directory when it is <db>.runs/<hash> with neither it nor <db>.runs a
// symlink (canonical path checked), else nothing. stored: jobs.run_dir as stored.
std::optional<std::filesystem::path> served_run_dir(const std::string& db_path,
                                                    const std::string& hash,
                                                    const std::string& stored);

struct RunDirEntry {
  std::string name;
  std::uintmax_t bytes = 0;
};

// The regular files directly in dir whose names are servable (symlinks, directories and
// special files left out), by name.
std::vector<RunDirEntry> servable_files(const std::filesystem::path& dir);

// Whether dir/name is a servable regular file now (lstat: a symlink is not).
bool is_servable_file(const std::filesystem::path& dir, const std::string& name);

}  // namespace gransweep::runner
