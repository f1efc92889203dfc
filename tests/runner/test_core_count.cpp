// The cores a runner may use: cgroup v2 cpu.max texts, and the affinity mask.
#include <gtest/gtest.h>
#include <sched.h>

#include "core_count.hpp"

using gransweep::runner::cores_of_cpu_max;
using gransweep::runner::usable_cores;

TEST(CoreCount, CpuMaxQuotaIsRoundedUpToWholeCores) {
  EXPECT_EQ(cores_of_cpu_max("max 100000"), std::nullopt);  // no limit
  EXPECT_EQ(cores_of_cpu_max("200000 100000"), 2);
  EXPECT_EQ(cores_of_cpu_max("150000 100000"), 2);  // 1.5 cores: two threads may run
  EXPECT_EQ(cores_of_cpu_max("50000 100000"), 1);
  EXPECT_EQ(cores_of_cpu_max("100000 100000"), 1);
  EXPECT_EQ(cores_of_cpu_max(""), std::nullopt);
  EXPECT_EQ(cores_of_cpu_max("lots 100000"), std::nullopt);
  EXPECT_EQ(cores_of_cpu_max("100000 0"), std::nullopt);
}

TEST(CoreCount, AffinityMaskBoundsTheCount) {
  cpu_set_t saved;
  ASSERT_EQ(sched_getaffinity(0, sizeof(saved), &saved), 0);
  EXPECT_LE(usable_cores(), CPU_COUNT(&saved));
  EXPECT_GE(usable_cores(), 1);
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &saved)) {
      CPU_SET(cpu, &one);
      break;
    }
  }
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  EXPECT_EQ(usable_cores(), 1);
  ASSERT_EQ(sched_setaffinity(0, sizeof(saved), &saved), 0);
}
