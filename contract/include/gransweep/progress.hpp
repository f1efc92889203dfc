// What a run tells its caller while it steps (dem-run's progress display). The run fills a
// Progress from state it keeps anyway and never reads anything back, so reporting cannot
// change a result.
#pragma once

#include <functional>
#include <optional>
#include <string_view>

namespace gransweep {

struct Progress {
  // "consolidate", "settle" (specimen preparation), "shear", "cyclic" or "free". A phase
  // starts with a report at its first step and ends with one of fraction 1.
  std::string_view phase;
  // Part of the phase done, in [0, 1]: steps / total where the total is known, otherwise an
  // estimate from the equilibrium criteria (that estimate can fall back; displays keep the
  // highest). Exactly 1 only in the phase's last report.
  double fraction = 0;
  double steps = 0;              // steps done in this phase (a resumed shear counts from step 0)
  double total_steps = 0;        // 0 when unknown (preparation ends on criteria)
  std::optional<double> strain;  // shear strain u / h0
  std::optional<double> mu_s;    // slip friction of the latest sample
  int cycle = 0;                 // cyclic: the current cycle, 1-based
  int cycles = 0;                // cyclic: of how many
};

using ProgressFn = std::function<void(const Progress&)>;

// How often runs report, in steps: often enough for a display throttled by wall time, rare
// enough to cost nothing beside a step.
inline constexpr double kProgressEverySteps = 100;

}  // namespace gransweep
