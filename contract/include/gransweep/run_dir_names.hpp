// The files of a run directory, named once: dem-run writes them and dem-sweep reads them
// (the run directory is where the kernel and the runner meet; README, "Run directory"),
// and the Python package reads them off this file (python/CMakeLists.txt): keep each name
// a string literal on one line.
#pragma once

#include <cstddef>
#include <string>

namespace gransweep::run_dir {

inline constexpr const char* kScene = "scene.json";          // the resolved scene it ran
inline constexpr const char* kSummary = "summary.json";      // schemas/summary.schema.json
inline constexpr const char* kCheckpoint = "checkpoint.h5";  // a run to resume
// A shear run's state one step before its end (a checkpoint): dem-run --continue goes on
// from it to more strain, bitwise as one longer run (the last step of a run is cut short
// to land on max_strain, so the final state itself is not on the longer run's path).
inline constexpr const char* kContinue = "continue.h5";
inline constexpr const char* kSpecimen = "specimen.h5";      // the prepared packing
inline constexpr const char* kSeries = "series.h5";          // the time series
inline constexpr const char* kSnapshots = "snapshots.xmf";   // the snapshots' collection
inline constexpr const char* kWorkerLog = "worker.log";      // dem-sweep: the worker's output
inline constexpr const char* kProgress = "progress.json";    // a worker's latest progress

// snapshot_000.h5, snapshot_001.h5, ...: snapshot k (three digits at least).
inline constexpr const char* kSnapshotPrefix = "snapshot_";
inline constexpr const char* kSnapshotSuffix = ".h5";
inline std::string snapshot(std::size_t k) {
  std::string digits = std::to_string(k);
  if (digits.size() < 3) digits.insert(0, 3 - digits.size(), '0');
  return kSnapshotPrefix + digits + kSnapshotSuffix;
}

// dir/name, as dem-run spells paths.
inline std::string in(const std::string& dir, const char* name) {
  return dir + "/" + name;
}

}  // namespace gransweep::run_dir
