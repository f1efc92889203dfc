// Periodic faces are invisible to the physics: a contact across a face acts exactly as
// the same contact inside the box, and a pair that crosses the faces many times while
// in contact keeps its history (tangential and rolling springs) intact.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace gransweep::testing {
namespace {

ContactParams all_effects() {
  ContactParams c;  // Table 1 defaults: friction, rolling, twisting, damping, E_r = 2
  c.damping = 0.2;
  return c;
}

// An oblique, spinning impact of two spheres centred around `centre`.
Particles oblique_pair(const Vec3& centre, const Vec3& drift) {
  Particles p;
  const double ra = 150e-6, rb = 100e-6;
  const Vec3 offset(0.6 * (ra + rb), 0.75 * (ra + rb), 0.35 * (ra + rb));
  p.add(centre + 0.5 * offset, drift + Vec3(-0.4, -0.5, -0.1), Vec3(300, -500, 800), ra, kDensity);
  p.add(centre - 0.5 * offset, drift + Vec3(0.3, 0.4, 0.2), Vec3(-200, 100, 0), rb, kDensity);
  return p;
}

System pair_system(const Vec3& centre, const Vec3& drift, double kn_scale, double box_side) {
  Box box;
  box.size = Vec3(box_side, box_side, box_side);
  ContactParams c = all_effects();
  c.kn *= kn_scale;
  c.ks *= kn_scale;
  Particles p = oblique_pair(centre, drift);
  const double dt = 0.05 * std::sqrt(mass_of(100e-6) * 0.4 * 100e-6 * 100e-6 / c.kr);
  return System(box, p, c, SystemConfig{dt, 40e-6, 0.5});
}

void expect_same_ledger(const EnergyLedger& a, const EnergyLedger& b, double tol) {
  const double scale = a.kinetic_initial;
  EXPECT_NEAR(a.dissipated().normal, b.dissipated().normal, tol * scale);
  EXPECT_NEAR(a.dissipated().tangential, b.dissipated().tangential, tol * scale);
  EXPECT_NEAR(a.dissipated().rolling, b.dissipated().rolling, tol * scale);
  EXPECT_NEAR(a.dissipated().twisting, b.dissipated().twisting, tol * scale);
  EXPECT_NEAR(a.stored.total(), b.stored.total(), tol * scale);
  EXPECT_NEAR(a.damped(), b.damped(), tol * scale);
}

// Box::wrap always lands in [0, L), also at the round-off ends: just below L (where
// x / L == 1 and x - L * 1 would be a tiny negative) and just below 0.
TEST(Periodicity, WrapStaysInsideTheBoxAtRoundOffEnds) {
  Box box;
  box.size = Vec3(1.1e-3, 3.0, 0.7);
  for (int k = 0; k < 3; ++k) {
    const double L = box.size[k];
    for (double x : {std::nextafter(L, 0.0), std::nextafter(std::nextafter(L, 0.0), 0.0), L, -0.0,
                     std::nextafter(0.0, -1.0), -1e-300, -L, std::nextafter(-L, 0.0),
                     std::nextafter(2 * L, 0.0), 7.5 * L, -1e6 * L}) {
      Vec3 p(0.5 * box.size[0], 0.5 * box.size[1], 0.5 * box.size[2]);
      p[k] = x;
      box.wrap(p);
      EXPECT_GE(p[k], 0.0) << "axis " << k << ", x = " << x;
      EXPECT_LT(p[k], L) << "axis " << k << ", x = " << x;
    }
  }
}

TEST(Periodicity, ContactAcrossAFaceActsAsInside) {
  const double side = 2e-3;
  System inside = pair_system(Vec3(1e-3, 1e-3, 1e-3), Vec3::Zero(), 1.0, side);
  System across = pair_system(Vec3(1e-5, 2e-3 - 1e-5, 1e-5), Vec3::Zero(), 1.0, side);
  std::size_t touching_steps = 0;
  double peak_force = 0, worst_difference = 0;
  for (int k = 0; k < 4000; ++k) {
    inside.step();
    across.step();
    touching_steps += inside.touching_count();
    ASSERT_EQ(inside.touching_count(), across.touching_count()) << "step " << k;
    for (int p = 0; p < 2; ++p) {
      peak_force = std::max(peak_force, inside.particles().f[p].norm());
      worst_difference =
          std::max(worst_difference, (inside.particles().f[p] - across.particles().f[p]).norm());
    }
  }
  ASSERT_GT(touching_steps, 50u);
  EXPECT_LT(worst_difference, 1e-9 * peak_force);
  expect_same_ledger(inside.ledger(), across.ledger(), 1e-9);
  EXPECT_GT(inside.ledger().dissipated().tangential, 0.0);
  EXPECT_GT(inside.ledger().dissipated().rolling + inside.ledger().stored.rolling, 0.0);
}

TEST(Periodicity, PairCrossingFacesManyTimesKeepsItsHistory) {
  // Soft springs make the contact last long; a fast common drift carries the pair across
  // all three faces many times while it is in contact. Galilean invariance: the contact
  // must evolve exactly as for the pair at rest.
  const double side = 1.2e-3;
  const Vec3 drift(291.0, -183.0, 129.0);  // m/s
  System resting = pair_system(Vec3(0.6e-3, 0.6e-3, 0.6e-3), Vec3::Zero(), 1e-3, side);
  System moving = pair_system(Vec3(0.6e-3, 0.6e-3, 0.6e-3), drift, 1e-3, side);
  std::size_t touching_steps = 0, steps = 0;
  double travelled = 0;
  for (; steps < 200000; ++steps) {
    resting.step();
    moving.step();
    touching_steps += moving.touching_count();
    travelled += drift.norm() * moving.dt();
    ASSERT_EQ(resting.touching_count(), moving.touching_count()) << "step " << steps;
    if (touching_steps > 0 && moving.touching_count() == 0) break;
  }
  const double crossings = travelled / side;
  std::printf("contact lasted %zu steps, %.0f face crossings, %zu neighbour builds\n",
              touching_steps, crossings, moving.neighbors().builds());
  EXPECT_GT(crossings, 20);
  expect_same_ledger(resting.ledger(), moving.ledger(), 1e-7);
  EXPECT_GT(resting.ledger().dissipated().tangential, 1e-3 * resting.ledger().kinetic_initial);
  for (int p = 0; p < 2; ++p) {
    EXPECT_LT((resting.particles().v[p] + drift - moving.particles().v[p]).norm(), 1e-7);
    EXPECT_LT((resting.particles().w[p] - moving.particles().w[p]).norm(), 1e-5);
  }
}

}  // namespace
}  // namespace gransweep::testing
