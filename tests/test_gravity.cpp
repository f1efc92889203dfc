// Gravity on free particles: free fall is exact under velocity Verlet (constant force),
// its work enters the ledger as work_gravity, and a collision while falling still
// closes the balance. A scene without gravity runs the kernel without it.
#include <gtest/gtest.h>

#include <cmath>

#include "gransweep/errors.hpp"
#include "gransweep/scene.hpp"
#include "test_support.hpp"

namespace gransweep::testing {
namespace {

TEST(Gravity, FreeFallIsExactAndItsWorkIsTheKineticEnergyGained) {
  const double r = 100e-6, dt = 1e-6;
  const Vec3 g(0.0, -9.81, 0.0);
  Box box;
  box.size = Vec3(1e-2, 1e-2, 1e-2);
  Particles p;
  p.add(Vec3(5e-3, 5e-3, 5e-3), Vec3(0.01, 0, 0), Vec3::Zero(), r, kDensity);
  System s(box, p, frictionless_elastic(), SystemConfig{dt, 0.4 * r, 0.5});
  s.set_gravity(g);
  const int steps = 2000;
  s.run(steps);
  const double t = steps * dt;
  const Vec3& v = s.particles().v[0];
  const Vec3& x = s.particles().x[0];
  EXPECT_NEAR(v[1], g[1] * t, 1e-12);
  EXPECT_NEAR(x[1], 5e-3 + 0.5 * g[1] * t * t, 1e-12);
  EXPECT_NEAR(x[0], 5e-3 + 0.01 * t, 1e-12);
  const double m = s.particles().m[0];
  const double gained = 0.5 * m * (v.squaredNorm() - 0.01 * 0.01);
  EXPECT_NEAR(s.ledger().work_gravity, gained, 1e-9 * gained);
  EXPECT_LT(s.ledger().balance_error(), 1e-9);
}

TEST(Gravity, LedgerClosesWhenParticlesCollideWhileFalling) {
  const double r = 100e-6;
  ContactParams c = frictionless_elastic();
  c.er = 2.0;
  c.mu_p = 0.4;
  const double dt = 0.02 * std::sqrt(mass_of(r) / c.ku());
  Box box;
  box.size = Vec3(4e-3, 4e-3, 4e-3);
  Particles p;
  // An upper sphere overtakes a lower one (both fall; the upper one faster), off-centre
  // so that friction works too.
  p.add(Vec3(2e-3, 2e-3, 2e-3), Vec3(0, -0.1, 0), Vec3::Zero(), r, kDensity);
  p.add(Vec3(2e-3 + 0.5 * r, 2e-3 + 2.2 * r, 2e-3), Vec3(0, -0.5, 0), Vec3::Zero(), r, kDensity);
  System s(box, p, c, SystemConfig{dt, 0.4 * r, 0.5});
  s.set_gravity(Vec3(0, -9.81, 0));
  bool touched = false;
  for (int i = 0; i < 400000 && !(touched && s.touching_count() == 0); ++i) {
    s.step();
    touched = touched || s.touching_count() > 0;
  }
  ASSERT_TRUE(touched);
  EXPECT_GT(s.ledger().work_gravity, 0.0);
  EXPECT_GT(s.ledger().dissipated().normal, 0.0);
  EXPECT_LT(s.ledger().balance_error(), 1e-3);  // the contact's trapezoid error, as without gravity
}

TEST(Gravity, SceneKeyIsReadAndRefusedInSimpleShear) {
  const Scene free = load_scene_text(R"({"kind": "free", "box": {"size": [1, 1, 1]},
      "particles": [{"x": [0.5, 0.5, 0.5], "r": 0.01}], "time": {"duration": 1e-3},
      "gravity": [0, -9.81, 0]})");
  EXPECT_EQ(free.gravity, Vec3(0, -9.81, 0));
  try {
    load_scene_text(R"({"kind": "simple_shear", "gravity": [0, -9.81, 0]})");
    FAIL() << "gravity accepted in a simple_shear scene";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("/gravity"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gransweep::testing
