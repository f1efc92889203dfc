#include "gransweep/window_stats.hpp"

#include <algorithm>
#include <cmath>

namespace gransweep {

WindowStats window_stats(const std::vector<double>& values, int batches) {
  WindowStats s;
  s.samples = values.size();
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  double var = 0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std = values.size() > 1 ? std::sqrt(var / static_cast<double>(values.size() - 1)) : 0.0;
  // Batch means: split into `batches` consecutive blocks; the scatter of the block means
  // estimates the error of the overall mean.
  const std::size_t b = std::min<std::size_t>(static_cast<std::size_t>(batches), values.size());
  if (b < 2) return s;
  std::vector<double> means(b, 0.0);
  for (std::size_t k = 0; k < b; ++k) {
    const std::size_t lo = k * values.size() / b, hi = (k + 1) * values.size() / b;
    for (std::size_t i = lo; i < hi; ++i) means[k] += values[i];
    means[k] /= static_cast<double>(hi - lo);
  }
  double bvar = 0;
  for (double m : means) bvar += (m - s.mean) * (m - s.mean);
  s.sem = std::sqrt(bvar / static_cast<double>(b - 1) / static_cast<double>(b));
  return s;
}

}  // namespace gransweep
