// dem-run's progress on stderr: per phase, the percentage (never falling within a phase),
// strain and mu_s while shearing, steps/s and an ETA; then one closing line. Printing is
// throttled by wall time, whatever the rate of reports.
#pragma once

#include <cstdio>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/progress.hpp"

namespace gransweep {

class ProgressDisplay {
 public:
  using Clock = std::function<double()>;  // monotonic seconds
  static Clock steady_clock();

  // terminal: one line rewritten in place (\r), ended when its phase ends; otherwise one
  // line per update, for logs. interval_s: least wall time between two updates of a phase
  // (its first report waits for it off a terminal; its last one never waits).
  ProgressDisplay(std::FILE* out, bool terminal, double interval_s, Clock now = steady_clock());

  void report(const Progress& p);
  // Ends a half-written terminal line, so that other output starts on its own line.
  void end_line();

 private:
  std::FILE* out_;
  bool terminal_;
  double interval_;
  Clock now_;
  std::string phase_;
  double shown_ = 0;  // the highest fraction reported in this phase
  double start_time_ = 0, start_steps_ = 0;
  double last_print_ = -std::numeric_limits<double>::infinity();
  bool open_line_ = false;
};

// The one line that ends a run: what ran, its key numbers, wall time, the summary's path.
//   done: simple_shear, 4000 steps, mu_s 0.312 +- 0.004 (sem), ..., wall 12.3 s; wrote
//   DIR/summary.json
std::string done_line(const nlohmann::json& summary, const std::string& summary_path,
                      double wall_seconds);

// 2.34 -> "2.3 s", 75 -> "75 s", 135 -> "2m15s", 7300 -> "2h01m".
std::string format_duration(double seconds);

}  // namespace gransweep
