// Same scene, same result, bit for bit, whatever the OpenMP thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "gransweep/parallel.hpp"
#include "gransweep/stable_dt.hpp"
#include "test_support.hpp"

namespace gransweep::testing {
namespace {

struct Snapshot {
  std::vector<Vec3> x, v, w;
  EnergyLedger ledger;
  std::size_t listed_pairs = 0;
};

Snapshot run_with_threads(int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  // above the serial threshold, so loops really run on several threads
  const GasSpec g{.count = 2500,
                  .r_min = 60e-6,
                  .r_max = 200e-6,
                  .solid_fraction = 0.35,
                  .speed = 2.0,
                  .spin = 2000.0,
                  .seed = 42};
  auto [box, particles] = make_gas(g);
  ContactParams c;  // every effect on: friction, rolling, twisting, damping, E_r = 2
  c.kr = 1e-5;
  c.ktw = 1e-5;
  const double dt = 0.15 * estimate_stable_step(c, particles).dt;
  // A skin of one smallest diameter lists more than 4 kParallelMin pairs (3.5 per particle).
  System s(box, particles, c, SystemConfig{dt, 2.0 * 60e-6, 0.5});
  s.run(800);
  omp_set_num_threads(saved);
  return {s.particles().x, s.particles().v, s.particles().w, s.ledger(),
          s.neighbors().contacts().size()};
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// Threads take shares of the chunks that follow their busy times, so the assignment
// differs from run to run; with 3 threads on fewer cores it moves all the time.
TEST(Determinism, OneTwoAndThreeThreadsGiveBitwiseIdenticalResults) {
  const Snapshot one = run_with_threads(1);
  EXPECT_GT(one.listed_pairs, static_cast<std::size_t>(4 * kParallelMin));  // contact loop threaded
  EXPECT_GT(one.ledger.dissipated().tangential, 0.0);                       // friction really acted
  for (const int threads : {2, 3}) {
    const Snapshot other = run_with_threads(threads);
    EXPECT_TRUE(bitwise_equal(one.x, other.x)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(one.v, other.v)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(one.w, other.w)) << threads << " threads";
    EXPECT_EQ(std::memcmp(&one.ledger, &other.ledger, sizeof(EnergyLedger)), 0)
        << threads << " threads";
  }
}

}  // namespace
}  // namespace gransweep::testing
