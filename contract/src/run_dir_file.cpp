#include "gransweep/run_dir_file.hpp"

#include "gransweep/input_file.hpp"
#include "gransweep/message_text.hpp"

namespace gransweep {

std::string read_run_dir_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                              Oversize oversize) {
  try {
    return read_regular_file(
        path.string(), {max_bytes, /*follow_symlinks=*/false, oversize == Oversize::kReadTail});
  } catch (const InputFileError& e) {
    throw RunDirFileError("cannot read " + echoed(path.string()) + ": " + e.what() +
                          " (a run directory's files are read only as regular files of the "
                          "directory itself)");
  }
}

}  // namespace gransweep
