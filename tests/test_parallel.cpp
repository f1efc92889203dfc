// The threads' shares of a loop: every chunk exactly once, and boundaries that follow
// the busy times.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <vector>

#include "gransweep/parallel.hpp"

namespace gransweep {
namespace {

std::vector<int> visits_per_chunk(ChunkShares& shares, std::int64_t chunks, int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  std::vector<std::atomic<int>> visits(chunks);
  for (int run = 0; run < 20; ++run) {
    shares.run(chunks, true, [&](std::int64_t first, std::int64_t end) {
      for (std::int64_t c = first; c < end; ++c) visits[c].fetch_add(1);
    });
  }
  omp_set_num_threads(saved);
  std::vector<int> out;
  for (const auto& v : visits) out.push_back(v.load());
  return out;
}

TEST(ChunkShares, EveryChunkRunsOncePerRunForAnyThreadCount) {
  for (const int threads : {1, 2, 3, 5}) {
    ChunkShares shares;
    const auto visits = visits_per_chunk(shares, 11, threads);
    for (std::size_t c = 0; c < visits.size(); ++c)
      EXPECT_EQ(visits[c], 20) << "chunk " << c << ", " << threads << " threads";
  }
  ChunkShares few;  // more threads than chunks
  EXPECT_EQ(visits_per_chunk(few, 2, 5), (std::vector<int>{20, 20}));
}

TEST(ChunkShares, BoundaryMovesTowardTheLessBusyThread) {
  ChunkShares shares;
  shares.prepare(10, 2);
  EXPECT_EQ(shares.boundary(1), 5);
  // Thread 0 three times as busy: it hands chunks over, one at a time, but keeps one.
  std::int64_t last = shares.boundary(1);
  for (int run = 0; run < 200; ++run) {
    shares.rebalance({3.0, 1.0});
    EXPECT_LE(shares.boundary(1), last);
    EXPECT_LE(last - shares.boundary(1), 1);
    last = shares.boundary(1);
  }
  EXPECT_EQ(shares.boundary(1), 1);
  EXPECT_EQ(shares.boundary(2), 10);
  // Then thread 1 the busier one: the boundary comes back.
  for (int run = 0; run < 200; ++run) shares.rebalance({1.0, 3.0});
  EXPECT_EQ(shares.boundary(1), 9);
}

TEST(ChunkShares, GapsBelowOneChunkAndSingleOutliersMoveNothing) {
  ChunkShares shares;
  shares.prepare(10, 2);
  // Busy 1.05 against 0.95 over 10 chunks: the gap 0.1 is half a chunk's time (0.2).
  for (int run = 0; run < 100; ++run) shares.rebalance({1.05, 0.95});
  EXPECT_EQ(shares.boundary(1), 5);
  // One run with thread 0 held up (an interrupt) among balanced ones.
  shares.rebalance({1.6, 1.0});
  for (int run = 0; run < 20; ++run) shares.rebalance({1.0, 1.0});
  EXPECT_EQ(shares.boundary(1), 5);
}

TEST(ChunkShares, IdleTimeIsTheWaitForTheBusiestThread) {
  ChunkShares shares;
  shares.prepare(10, 3);
  shares.rebalance({1.0, 0.5, 0.75});
  EXPECT_DOUBLE_EQ(shares.idle_seconds(), 0.5 + 0.25);
}

TEST(ChunkShares, NewThreadCountStartsFromAnEvenSplit) {
  ChunkShares shares;
  shares.prepare(9, 2);
  for (int run = 0; run < 50; ++run) shares.rebalance({3.0, 1.0});
  shares.prepare(9, 3);
  EXPECT_EQ(shares.boundary(1), 3);
  EXPECT_EQ(shares.boundary(2), 6);
  EXPECT_EQ(shares.boundary(3), 9);
}

}  // namespace
}  // namespace gransweep
