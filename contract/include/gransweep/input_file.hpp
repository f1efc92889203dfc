// The one reader of files that come from outside the program: scenes, specimen files,
// specs and base files (named by a user), and run-directory files (written by a worker
// that may have left anything there). A file is read only when it is a regular file of
// bounded size: it is opened O_NONBLOCK, so a FIFO with no writer cannot block, and
// checked with fstat on that descriptor, so a device (/dev/zero) or a directory is refused
// before anything is read. The error carries the reason; callers prefix the field or file.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace gransweep {

class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct InputFileRules {
  std::uintmax_t max_bytes = 0;
  // Run-directory files: a symlink is refused, not followed (O_NOFOLLOW).
  bool follow_symlinks = true;
  // A larger file is read as its last max_bytes (a log's tail) instead of refused.
  bool tail_if_larger = false;
};

// Throws InputFileError unless `path` opens as a regular file within the rules.
void require_regular_file(const std::string& path, const InputFileRules& rules);

// The whole file (or its tail), under the rules.
std::string read_regular_file(const std::string& path, const InputFileRules& rules);

}  // namespace gransweep
