// Statistics of a time series over a window: mean, standard deviation, and the standard
// error of the mean from batch means (consecutive samples are correlated, so std/sqrt(n)
// would understate the noise).
#pragma once

#include <vector>

namespace gransweep {

struct WindowStats {
  double mean = 0, std = 0, sem = 0;
  std::size_t samples = 0;
};

WindowStats window_stats(const std::vector<double>& values, int batches = 5);

}  // namespace gransweep
