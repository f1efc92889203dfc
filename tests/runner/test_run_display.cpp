// The runner's ETA: running jobs end after the seconds their own progress gives (or the
// mean job time less what they ran), pending jobs go to the first worker free.
#include <gtest/gtest.h>

#include "run_display.hpp"

using gransweep::runner::campaign_eta;
using gransweep::runner::RunningJob;

TEST(CampaignEta, RunningJobsFromTheirProgressPendingOnTheFirstFreeWorker) {
  // Worker A: 10 s left by its progress; worker B: unknown, 3 s into a mean of 8 (5 left).
  // Three pending jobs of 8 s: B at 5 -> 13, A at 10 -> 18, B at 13 -> 21.
  const std::vector<RunningJob> running = {{10.0, 2.0}, {std::nullopt, 3.0}};
  EXPECT_DOUBLE_EQ(*campaign_eta(running, 3, 2, 8.0), 21.0);
  EXPECT_DOUBLE_EQ(*campaign_eta(running, 0, 2, 8.0), 10.0);  // nothing pending
  // A third, idle worker takes the first pending job at once: {0, 5, 10} -> 8, 13, 16.
  EXPECT_DOUBLE_EQ(*campaign_eta(running, 3, 3, 8.0), 16.0);
  // A job past the mean has nothing left, not a negative time.
  EXPECT_DOUBLE_EQ(*campaign_eta({{std::nullopt, 30.0}}, 0, 1, 8.0), 0.0);
}

TEST(CampaignEta, UnknownUntilAJobTimeIsKnown) {
  // Nothing finished yet: known only when every running job reports its seconds left
  // and nothing is pending.
  EXPECT_EQ(campaign_eta({{std::nullopt, 1.0}}, 0, 1, std::nullopt), std::nullopt);
  EXPECT_EQ(campaign_eta({{4.0, 1.0}}, 2, 2, std::nullopt), std::nullopt);
  EXPECT_DOUBLE_EQ(*campaign_eta({{4.0, 1.0}, {6.0, 1.0}}, 0, 2, std::nullopt), 6.0);
}
