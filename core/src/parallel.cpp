#include "gransweep/parallel.hpp"

#include <algorithm>

namespace gransweep {

void ChunkShares::prepare(std::int64_t chunks, int threads) {
  threads = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(threads, chunks)));
  if (this->threads() == threads && boundary_.back() == chunks) return;
  boundary_.resize(threads + 1);
  for (int t = 0; t <= threads; ++t) boundary_[t] = chunks * t / threads;
  busy_.assign(threads, Busy{});
  busy_seconds_.assign(threads, 0.0);
  smoothed_gap_.assign(threads + 1, 0.0);
}

void ChunkShares::rebalance(const std::vector<double>& busy) {
  const int n = threads();
  double total = 0, longest = 0;
  for (int t = 0; t < n; ++t) {
    total += busy[t];
    longest = std::max(longest, busy[t]);
  }
  idle_seconds_ += n * longest - total;
  const double per_chunk = total / static_cast<double>(boundary_.back());
  // Smoothing over a few steps keeps a single interrupt from moving a boundary.
  constexpr double kWeight = 0.25;
  for (int s = 1; s < n; ++s) {
    double& gap = smoothed_gap_[s];
    gap += kWeight * ((busy[s - 1] - busy[s]) - gap);
    if (gap > per_chunk && boundary_[s] - 1 > boundary_[s - 1]) {
      --boundary_[s];
      gap = 0;
    } else if (gap < -per_chunk && boundary_[s] + 1 < boundary_[s + 1]) {
      ++boundary_[s];
      gap = 0;
    }
  }
}

}  // namespace gransweep
