// Convergence in the shear velocity: as the inertial number falls into the quasi-static
// regime (I <~ 1e-3), mu_s_mean stops depending on the velocity (runs differ by less
// than their statistical noise), while an inertial run (I ~ 0.1) is clearly off.
#include <gtest/gtest.h>

#include <cmath>

#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

struct Point {
  double inertial_number, mu_s, sem;
};

Point shear_at(const ScratchDir& dir, double velocity) {
  nlohmann::json scene =
      nlohmann::json::parse(read_text(fs::path(GRANSWEEP_SOURCE_DIR) / "sweeps/scenes/quick.json"));
  scene["specimen"]["scale"] = 0.03;  // 525 spheres
  scene["loading"]["shear_velocity"] = velocity;
  std::string name = "v";  // built in two steps: GCC 12 warns (-Wrestrict) on "v" + s
  name += std::to_string(velocity);
  const nlohmann::json s = run_shear(dir / name, scene);
  return {s["inertial_number"], s["mu_s_mean"], s["mu_s_sem"]};
}

double sigmas_apart(const Point& a, const Point& b) {
  return std::abs(a.mu_s - b.mu_s) / std::hypot(a.sem, b.sem);
}

TEST(QuasiStaticConvergence, SlipFrictionStopsDependingOnVelocityAsInertiaVanishes) {
  ScratchDir dir;
  const Point slow = shear_at(dir, 0.08), quasi = shear_at(dir, 0.32),
              inertial = shear_at(dir, 20.0);
  RecordProperty("inertial_numbers", std::to_string(slow.inertial_number) + " " +
                                         std::to_string(quasi.inertial_number) + " " +
                                         std::to_string(inertial.inertial_number));
  RecordProperty("mu_s", std::to_string(slow.mu_s) + "+-" + std::to_string(slow.sem) + " " +
                             std::to_string(quasi.mu_s) + "+-" + std::to_string(quasi.sem) + " " +
                             std::to_string(inertial.mu_s) + "+-" + std::to_string(inertial.sem));
  // Measured (2026-12-14): I = 5.6e-4, 2.2e-3, 0.13; mu_s = 0.804 +- 0.015,
  // 0.806 +- 0.016, 1.19 +- 0.04: 0.07 and 8.5 standard errors apart. The inertial run
  // was at I = 0.066 (v = 10) before; there the gap (0.08-0.10) came out anywhere from
  // 6.3 to 2.8 standard errors as round-off changed the trajectory, because a 525-sphere
  // layer fluctuates slowly and its batch-means error varies twofold between trajectories.
  EXPECT_LT(slow.inertial_number, 1e-3);
  EXPECT_GT(inertial.inertial_number, 0.03);
  EXPECT_LT(sigmas_apart(slow, quasi), 3.0);
  EXPECT_GT(sigmas_apart(slow, inertial), 4.0);
  EXPECT_GT(inertial.mu_s, slow.mu_s);  // inertia adds to the shear resistance
}

}  // namespace
}  // namespace gransweep::testing
