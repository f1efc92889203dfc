// dem-run --progress-file PATH: the latest progress as a small JSON file, rewritten
// atomically at most every few seconds, for a runner's ETA (dem-sweep run passes
// DIR/progress.json). Reporting reads only what the run hands over: results do not change.
//   {"phase": "shear", "fraction": 0.42, "steps": 4200, "total_steps": 10000,
//    "steps_per_second": 5300, "eta_seconds": 1.1}     (eta_seconds null: not known)
#pragma once

#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "gransweep/progress.hpp"

namespace gransweep {

// The file's content for a report: the phase's rate since it started, and the seconds
// the phase has left when its total is known (shear, cyclic, free) and the rate measured.
nlohmann::json progress_json(const Progress& p, double phase_steps, double phase_seconds);

// A job's seconds to go from such a file's content, when its phase has a known length
// and a measured rate; nullopt otherwise (a runner's ETA then falls back on job times).
std::optional<double> progress_seconds_left(const nlohmann::json& progress);

class ProgressFile {
 public:
  using Clock = std::function<double()>;  // monotonic seconds
  ProgressFile(std::string path, double interval_s, Clock now);
  void report(const Progress& p);

 private:
  std::string path_;
  double interval_;
  Clock now_;
  std::string phase_;
  double start_time_ = 0, start_steps_ = 0;
  double last_write_ = -std::numeric_limits<double>::infinity();
};

}  // namespace gransweep
