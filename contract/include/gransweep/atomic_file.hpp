// Writing a file so that a reader sees either the old file or the whole new one, never a
// partial write: the run directory's files (summary.json, scene.json, progress.json, the
// HDF5 images) and the runner's own (Slurm task scripts).
#pragma once

#include <string>

namespace gransweep {

// Writes text to a temporary file in the same directory, fsyncs it and renames it over
// path; throws std::runtime_error naming the file and the system's reason.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace gransweep
