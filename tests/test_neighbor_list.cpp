// The Verlet/cell-list contact set equals a brute-force O(N^2) search, on polydisperse
// packings up to size ratio 10, through many rebuilds, periodic and open axes.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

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

namespace gransweep::testing {
namespace {

// 3000 resting spheres of 60-120 um at solid fraction 0.3.
auto resting_gas(unsigned seed) {
  return make_gas({.count = 3000,
                   .r_min = 60e-6,
                   .r_max = 120e-6,
                   .solid_fraction = 0.3,
                   .speed = 0.0,
                   .spin = 0.0,
                   .seed = seed});
}

// A rebuild carries every listed pair's state over by (i, j), starts new pairs fresh,
// counts the touching pairs that left, and keeps the compact index arrays in step with
// the list. Above kParallelMin particles, so the partners are found on several threads.
TEST(NeighborList, RebuildCarriesStatesByPairAndCountsDroppedLoadedPairs) {
  auto [box, particles] = resting_gas(5);
  NeighborList list(40e-6);
  list.rebuild(box, particles);
  // Mark each listed pair by its indices; every third one as touching.
  const auto mark = [](const Contact& k) { return 1e6 * k.i + k.j; };
  for (std::size_t c = 0; c < list.contacts().size(); ++c) {
    Contact& k = list.contacts()[c];
    k.state.delta_max = mark(k);
    k.state.touching = c % 3 == 0;
  }
  std::map<std::pair<int, int>, bool> before;
  for (const Contact& k : list.contacts()) before[{k.i, k.j}] = k.state.touching;

  // Move every particle by up to 60 um: pairs leave and enter the list.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-35e-6, 35e-6);
  for (auto& x : particles.x) {
    x += Vec3(u(rng), u(rng), u(rng));
    box.wrap(x);
  }
  const std::size_t dropped = list.rebuild(box, particles);

  std::size_t kept = 0, fresh = 0, expected_dropped = 0;
  std::set<std::pair<int, int>> after;
  for (const Contact& k : list.contacts()) {
    after.insert({k.i, k.j});
    const auto was = before.find({k.i, k.j});
    if (was != before.end()) {
      ++kept;
      EXPECT_EQ(k.state.delta_max, mark(k));
      EXPECT_EQ(k.state.touching, was->second);
    } else {
      ++fresh;
      EXPECT_EQ(k.state.delta_max, 0.0);
      EXPECT_FALSE(k.state.touching);
    }
  }
  for (const auto& [pair, touching] : before)
    if (touching && !after.count(pair)) ++expected_dropped;
  EXPECT_GT(kept, 1000u);
  EXPECT_GT(fresh, 100u);
  EXPECT_GT(expected_dropped, 10u);
  EXPECT_EQ(dropped, expected_dropped);

  // The list is in (i, j) order and the index arrays agree with it.
  const auto& contacts = list.contacts();
  EXPECT_TRUE(std::is_sorted(contacts.begin(), contacts.end(), [](const auto& a, const auto& b) {
    return std::pair(a.i, a.j) < std::pair(b.i, b.j);
  }));
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    ASSERT_EQ(list.partners()[c], static_cast<std::uint32_t>(contacts[c].j));
    ASSERT_EQ(list.owners()[c], static_cast<std::uint32_t>(contacts[c].i));
    ASSERT_EQ(list.touching_flags()[c], contacts[c].state.touching ? 1 : 0);
  }
  for (std::size_t p = 0; p < particles.size(); ++p) {
    for (std::uint32_t c = list.row_offset()[p]; c < list.row_offset()[p + 1]; ++c)
      ASSERT_EQ(contacts[c].i, static_cast<int>(p));
    for (std::uint32_t e = list.b_offset()[p]; e < list.b_offset()[p + 1]; ++e)
      ASSERT_EQ(contacts[list.b_contacts()[e]].j, static_cast<int>(p));
  }
  EXPECT_EQ(list.b_offset().back(), contacts.size());
}

// A rebuild rewrites the list in place: while the new list fits the capacity, there is no
// second list (the records stay where they are, so peak memory is one list). A list that
// outgrows it is reallocated once, with contact_list_capacity to spare, and still carries
// every state.
TEST(NeighborList, RebuildsInPlaceAndGrowsBeyondItsCapacityKeepingStates) {
  auto [box, particles] = resting_gas(6);
  NeighborList list(40e-6);
  list.rebuild(box, particles);
  ASSERT_GE(list.contacts().capacity(), contact_list_capacity(list.contacts().size()));
  const auto mark = [](const Contact& k) { return 1e6 * k.i + k.j; };
  const auto mark_all = [&] {
    for (Contact& k : list.contacts()) k.state.delta_max = mark(k);
  };
  const auto expect_marks_carried = [&](const std::set<std::pair<int, int>>& before) {
    std::size_t kept = 0, fresh = 0, wrong = 0;
    for (const Contact& k : list.contacts()) {
      if (before.count({k.i, k.j})) {
        ++kept;
        wrong += k.state.delta_max != mark(k);
      } else {
        ++fresh;
        wrong += k.state.delta_max != 0.0;
      }
    }
    EXPECT_EQ(wrong, 0u) << "states not carried by their pair";
    return std::pair(kept, fresh);
  };
  const auto pairs_now = [&] {
    std::set<std::pair<int, int>> out;
    for (const Contact& k : list.contacts()) out.insert({k.i, k.j});
    return out;
  };

  // Small moves: a few pairs in and out, within the capacity: the same memory.
  mark_all();
  auto before = pairs_now();
  const Contact* const where = list.contacts().data();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-4e-6, 4e-6);
  for (auto& x : particles.x) {
    x += Vec3(u(rng), u(rng), u(rng));
    box.wrap(x);
  }
  list.rebuild(box, particles);
  ASSERT_LE(list.contacts().size(), list.contacts().capacity());
  EXPECT_EQ(list.contacts().data(), where);
  const auto [kept, fresh] = expect_marks_carried(before);
  EXPECT_GT(kept, 1000u);
  EXPECT_GT(fresh, 0u);

  // Compress the packing by 8 %: about a quarter more pairs, beyond the capacity.
  mark_all();
  before = pairs_now();
  const std::size_t size_before = list.contacts().size();
  const std::size_t capacity_before = list.contacts().capacity();
  box.size *= 0.92;
  for (auto& x : particles.x) x *= 0.92;
  list.rebuild(box, particles);
  ASSERT_GT(list.contacts().size(), capacity_before) << size_before;
  EXPECT_GE(list.contacts().capacity(), contact_list_capacity(list.contacts().size()));
  const auto [kept2, fresh2] = expect_marks_carried(before);
  EXPECT_EQ(kept2, size_before);  // compression loses no pair
  EXPECT_GT(fresh2, size_before / 10);
  EXPECT_TRUE(std::is_sorted(
      list.contacts().begin(), list.contacts().end(),
      [](const auto& a, const auto& b) { return std::pair(a.i, a.j) < std::pair(b.i, b.j); }));
}

}  // namespace
}  // namespace gransweep::testing
