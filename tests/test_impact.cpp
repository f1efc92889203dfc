// Head-on impact of two equal spheres on the Walton–Braun spring: restitution
// sqrt(1/E_r), dissipation (1 - 1/E_r) of the approach energy, and a balance residual
// that is second order in dt.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace gransweep::testing {
namespace {

struct ImpactOutcome {
  double restitution;
  double dissipated_normal;
  double approach_energy;
  double balance_error;
  double normal_loading_work;  // the paper's eq. 20 normal "dissipation"
};

// dt_fraction: dt in units of sqrt(m / K_u). phase in [0, 1) shifts the initial gap by
// a fraction of one coarse step, i.e. where within a step the spheres first touch.
ImpactOutcome head_on(double er, double dt_fraction, double phase = 0.5) {
  const double r = 100e-6, speed = 0.5;
  ContactParams c = frictionless_elastic();
  c.er = er;
  const double t_unit = std::sqrt(mass_of(r) / c.ku());
  const double dt = dt_fraction * t_unit;
  const double gap = 0.1 * r + phase * 2 * speed * 0.08 * t_unit;
  Box box;
  box.size = Vec3(4e-3, 4e-3, 4e-3);
  Particles p;
  p.add(Vec3(2e-3 - r - gap / 2, 2e-3, 2e-3), Vec3(speed, 0, 0), Vec3::Zero(), r, kDensity);
  p.add(Vec3(2e-3 + r + gap / 2, 2e-3, 2e-3), Vec3(-speed, 0, 0), Vec3::Zero(), r, kDensity);
  System s(box, p, c, SystemConfig{dt, 0.4 * r, 0.5});
  const double approach = s.ledger().kinetic();
  // Run until the pair has separated and moved apart for a while.
  bool touched = false;
  for (int i = 0; i < 10000000; ++i) {
    s.step();
    touched = touched || s.touching_count() > 0;
    if (touched && s.touching_count() == 0 &&
        (s.particles().x[1] - s.particles().x[0]).norm() > 2.2 * r)
      break;
  }
  EXPECT_TRUE(touched);
  const double v_rel_after = s.particles().v[1][0] - s.particles().v[0][0];
  return {v_rel_after / (2 * speed), s.ledger().dissipated().normal, approach,
          s.ledger().balance_error(), s.ledger().normal_loading_work};
}

TEST(HeadOnImpact, RestitutionAndDissipationMatchWaltonBraun) {
  const ImpactOutcome o = head_on(2.0, 0.02);
  EXPECT_NEAR(o.restitution, std::sqrt(0.5), 0.005 * std::sqrt(0.5));
  EXPECT_NEAR(o.dissipated_normal, 0.5 * o.approach_energy, 0.005 * 0.5 * o.approach_energy);
  EXPECT_LT(o.balance_error, 1e-3);
  RecordProperty("restitution", std::to_string(o.restitution));
}

// The paper's eq. 20 books the whole loading trapezoid as dissipated: in a head-on impact
// that is all the approach energy (the virgin loading work), twice the true (1 - 1/E_r).
TEST(HeadOnImpact, PaperEq20BooksTheWholeLoadingWork) {
  const ImpactOutcome o = head_on(2.0, 0.02);
  EXPECT_NEAR(o.normal_loading_work, o.approach_energy, 0.005 * o.approach_energy);
  EXPECT_NEAR(o.normal_loading_work / o.dissipated_normal, 2.0, 0.02);
}

TEST(HeadOnImpact, ElasticSpringDissipatesNothing) {
  const ImpactOutcome o = head_on(1.0, 0.02);
  EXPECT_NEAR(o.restitution, 1.0, 1e-3);
  EXPECT_NEAR(o.dissipated_normal, 0.0, 1e-6 * o.approach_energy);
}

// The residual's constant depends on where within a step the spheres touch (the force
// switches on between steps), so the order is read off the mean over impact phases.
TEST(HeadOnImpact, BalanceErrorIsSecondOrderInDt) {
  double coarse = 0, fine = 0;
  const int phases = 8;
  for (int k = 0; k < phases; ++k) {
    const double phase = (k + 0.5) / phases;
    coarse += head_on(2.0, 0.04, phase).balance_error / phases;
    fine += head_on(2.0, 0.02, phase).balance_error / phases;
  }
  const double ratio = coarse / fine;
  std::printf("mean balance error dt=0.04: %.3e  dt=0.02: %.3e  ratio %.2f\n", coarse, fine, ratio);
  EXPECT_LT(coarse, 1e-3);
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

}  // namespace
}  // namespace gransweep::testing
