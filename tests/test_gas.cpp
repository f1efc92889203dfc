// An elastic, frictionless periodic gas: kinetic + stored energy is conserved without
// drift; the bounded error shrinks at second order in dt.
#include <gtest/gtest.h>

#include <cmath>

#include "gransweep/stable_dt.hpp"
#include "test_support.hpp"

namespace gransweep::testing {
namespace {

struct Drift {
  double max_relative;  // max over the run of |E(t) - E(0)| / E(0), E = kinetic + stored
  std::size_t collisions_seen;
};

Drift run_gas(double dt, double duration) {
  GasSpec g;
  g.count = 300;
  g.solid_fraction = 0.25;
  g.speed = 1.0;
  auto [box, particles] = make_gas(g);
  System s(box, particles, frictionless_elastic(), SystemConfig{dt, 40e-6, 0.5});
  const double e0 = s.ledger().kinetic() + s.ledger().stored.total();
  const auto steps = static_cast<std::uint64_t>(std::llround(duration / dt));
  Drift d{0, 0};
  for (std::uint64_t k = 0; k < steps; ++k) {
    s.step();
    const double e = s.ledger().kinetic() + s.ledger().stored.total();
    d.max_relative = std::max(d.max_relative, std::abs(e - e0) / e0);
    if (k % 100 == 0) d.collisions_seen += s.touching_count();
  }
  return d;
}

TEST(ElasticGas, EnergyConservedAtSmallDtForHundredThousandSteps) {
  // 100 um spheres: sqrt(m / K_n) = 9.6e-7 s, so dt = 1e-8 s is about 0.01 of it.
  const Drift d = run_gas(1e-8, 1e-3);
  std::printf("dt = 1e-8 s, 1e5 steps: max |dE|/E = %.3e\n", d.max_relative);
  EXPECT_GT(d.collisions_seen, 100u);  // it really is a colliding gas
  EXPECT_LT(d.max_relative, 1e-4);
}

TEST(ElasticGas, DriftAtDefaultSafetyShrinksAtSecondOrder) {
  Particles one;
  one.add(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 100e-6, kDensity);
  const double stable = estimate_stable_step(frictionless_elastic(), one).dt;
  const Drift coarse = run_gas(0.15 * stable, 2e-3);
  const Drift fine = run_gas(0.075 * stable, 2e-3);
  const double ratio = coarse.max_relative / fine.max_relative;
  std::printf("dt_safety 0.15: %.3e  0.075: %.3e  ratio %.2f\n", coarse.max_relative,
              fine.max_relative, ratio);
  EXPECT_LT(coarse.max_relative, 1e-2);
  EXPECT_GT(ratio, 2.5);
  EXPECT_LT(ratio, 6.0);
}

}  // namespace
}  // namespace gransweep::testing
