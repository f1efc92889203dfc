// Reading back a file of a run directory (summary.json, scene.json, worker.log). A run
// directory is written by a worker process and may hold anything by the time the runner
// reads it, so a file is read only if it is a regular file in the directory itself: a
// symlink is not followed (O_NOFOLLOW), a FIFO or device neither blocks nor streams
// forever (opened O_NONBLOCK, then fstat), and its size is bounded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace gransweep {

class RunDirFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What to do with a file larger than max_bytes: refuse it, or read its last max_bytes.
enum class Oversize { kRefuse, kReadTail };

// The file's contents. Throws RunDirFileError naming the file and the reason (missing,
// a symlink, not a regular file, too large).
std::string read_run_dir_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                              Oversize oversize = Oversize::kRefuse);

}  // namespace gransweep
