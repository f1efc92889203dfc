// Threading policy shared by the kernel loops.
//
// Every per-particle loop of a step runs over fixed chunks of particles, and every sum
// is taken chunk by chunk in a fixed order, so which thread works on which chunk never
// changes a result. ChunkShares only decides that assignment.
#pragma once

#include <omp.h>

#include <chrono>
#include <cstdint>
#include <vector>

namespace gransweep {

// Loops over fewer items than this run on one thread: opening a parallel region costs
// more than it saves there, and far more on a loaded machine where a waiting thread
// may be descheduled. Results do not depend on it (all sums use fixed chunks).
inline constexpr std::int64_t kParallelMin = 2048;

// Particles per chunk of the per-particle loops: the unit of the fixed-order sums and
// of the threads' shares.
inline constexpr std::int64_t kParticleChunk = 256;

inline std::int64_t chunk_count(std::int64_t particles) {
  return (particles + kParticleChunk - 1) / kParticleChunk;
}

// The threads' shares of one loop over chunks, kept from step to step: one contiguous
// run of chunks per thread, so that a thread finds its particles in its own cache, and
// moved a chunk at a time toward equal busy times. Equal numbers of chunks are not
// equal work (rows early in the pair list hold more pairs, late particles more B-side
// loads) nor equal time (one core of a shared machine may be slowed for a while).
class ChunkShares {
 public:
  // Runs body(first, end) over chunks [first, end) on every thread of a parallel region
  // (on the calling thread alone unless `parallel`), then rebalances.
  template <class Body>
  void run(std::int64_t chunks, bool parallel, Body&& body) {
    prepare(chunks, parallel ? omp_get_max_threads() : 1);
    if (threads() == 1) {
      body(std::int64_t{0}, chunks);
      return;
    }
#pragma omp parallel num_threads(threads())
    {
      const int thread = omp_get_thread_num();
      const int team = omp_get_num_threads();
      if (team == threads()) {
        const auto start = std::chrono::steady_clock::now();
        body(boundary_[thread], boundary_[thread + 1]);
        busy_[thread].seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      } else {  // a smaller team than asked for: an even split, not timed
        body(chunks * thread / team, chunks * (thread + 1) / team);
      }
    }
    for (int t = 0; t < threads(); ++t) busy_seconds_[t] = busy_[t].seconds;
    rebalance(busy_seconds_);
  }

  int threads() const {
    return static_cast<int>(boundary_.size()) - 1;
  }
  // Thread t's run is [boundary(t), boundary(t + 1)).
  std::int64_t boundary(int t) const {
    return boundary_[t];
  }

  // Fixes the numbers of chunks and threads; an even split if either changed.
  void prepare(std::int64_t chunks, int threads);
  // After a run whose threads were busy for busy_seconds[t]: moves each boundary
  // between two threads one chunk toward the one less busy, when their busy times
  // (smoothed over runs) differ by more than one chunk's.
  void rebalance(const std::vector<double>& busy_seconds);
  // Thread-seconds spent waiting at the end of the loop for the busiest thread, so far.
  double idle_seconds() const {
    return idle_seconds_;
  }

 private:
  std::vector<std::int64_t> boundary_{0, 0};
  struct alignas(64) Busy {  // one cache line per thread: written concurrently
    double seconds = 0;
  };
  std::vector<Busy> busy_;
  std::vector<double> busy_seconds_;
  std::vector<double> smoothed_gap_;  // per boundary: busy time left minus right
  double idle_seconds_ = 0;
};

}  // namespace gransweep
