// The Verlet/cell-list contact set equals a brute-force O(N^2) search, on polydisperse
// packings up to size ratio 10, through many rebuilds, periodic and open axes.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace gransweep::testing {
namespace {

void expect_contacts_match_brute_force(const GasSpec& g, int steps, int check_every,
                                       std::size_t min_touching = 50) {
  auto [box, particles] = make_gas(g);
  ContactParams c = frictionless_elastic();
  c.er = 2.0;  // hysteretic, so pairs stay touching with f_n = 0 for a while
  const double r_min = *std::min_element(particles.r.begin(), particles.r.end());
  const double dt = 0.1 * std::sqrt(mass_of(r_min) / c.ku());
  System s(box, particles, c, SystemConfig{dt, 0.4 * r_min, 0.5});
  std::size_t checks = 0, touching = 0;
  for (int k = 1; k <= steps; ++k) {
    s.step();
    if (k % check_every) continue;
    const auto expected = brute_force_touching(s.box(), s.particles());
    ASSERT_EQ(s.touching_pairs(), expected) << "at step " << k;
    ++checks;
    touching += expected.size();
  }
  std::printf("%zu checks, %zu touching pairs seen, %zu neighbour builds\n", checks, touching,
              s.neighbors().builds());
  EXPECT_GT(touching, min_touching);       // the packing really collides
  EXPECT_GT(s.neighbors().builds(), 20u);  // and really rebuilds
}

TEST(NeighborList, MatchesBruteForceMonodisperse) {
  const GasSpec g{.count = 400, .solid_fraction = 0.35, .speed = 2.0, .seed = 7};
  expect_contacts_match_brute_force(g, 6000, 200);
}

TEST(NeighborList, MatchesBruteForceSizeRatioTen) {
  const GasSpec g{.count = 500,
                  .r_min = 40e-6,
                  .r_max = 400e-6,
                  .solid_fraction = 0.3,
                  .speed = 2.0,
                  .spin = 1000.0,
                  .seed = 11};
  expect_contacts_match_brute_force(g, 6000, 200);
}

TEST(NeighborList, MatchesBruteForceWithAnOpenAxis) {
  const GasSpec g{.count = 300,
                  .r_min = 50e-6,
                  .r_max = 200e-6,
                  .solid_fraction = 0.3,
                  .speed = 2.0,
                  .periodic = {true, false, true},
                  .seed = 3};
  expect_contacts_match_brute_force(g, 6000, 200);
}

TEST(NeighborList, TinyPeriodicBoxWithFewCellsPerAxis) {
  GasSpec g;  // box only a few cutoffs wide: 1 or 2 cells per axis
  g.count = 12;
  g.solid_fraction = 0.3;
  g.speed = 3.0;
  g.seed = 5;
  expect_contacts_match_brute_force(g, 20000, 100, 20);
}

}  // namespace
}  // namespace gransweep::testing
