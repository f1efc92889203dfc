// Files a user names as input (scenes, specimen files) are read only when they are
// regular files of bounded size: a FIFO, a device (/dev/zero) or a directory is refused
// before anything blocks or grows. The error carries the reason; callers prefix the
// field that named the file.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace gransweep {

class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputFileError unless `path` opens (without blocking) as a regular file of at
// most max_bytes.
void require_regular_file(const std::string& path, std::uintmax_t max_bytes);

// The whole file, under the same rule (a file that grows past max_bytes while it is read
// is refused too).
std::string read_regular_file(const std::string& path, std::uintmax_t max_bytes);

}  // namespace gransweep
