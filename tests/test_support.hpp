// Shared builders for the physics tests: random non-overlapping gases and small systems.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "gransweep/system.hpp"

namespace gransweep::testing {

constexpr double kDensity = 2650.0;

struct GasSpec {
  int count = 300;
  double r_min = 100e-6, r_max = 100e-6;  // radii drawn log-uniformly in [r_min, r_max]
  double solid_fraction = 0.2;
  double speed = 1.0;  // velocity components uniform in [-speed, speed] (m/s)
  double spin = 0.0;   // angular velocity components uniform in [-spin, spin]
  std::array<bool, 3> periodic{true, true, true};
  unsigned seed = 1;
};

// Random sequential addition of non-overlapping spheres in a cubic box sized for the
// requested solid fraction. Returns the box and the particles.
inline std::pair<Box, Particles> make_gas(const GasSpec& g) {
  std::mt19937_64 rng(g.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> radii(g.count);
  double volume = 0;
  for (auto& r : radii) {
    r = g.r_min * std::pow(g.r_max / g.r_min, unit(rng));
    volume += 4.0 / 3.0 * M_PI * r * r * r;
  }
  // Largest first, so the big spheres find room.
  std::sort(radii.rbegin(), radii.rend());
  Box box;
  const double side = std::cbrt(volume / g.solid_fraction);
  box.size = Vec3(side, side, side);
  box.periodic = g.periodic;
  Particles p;
  for (double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 200000) throw std::runtime_error("make_gas: packing too dense");
      Vec3 x(unit(rng) * side, unit(rng) * side, unit(rng) * side);
      bool free = true;
      for (std::size_t q = 0; q < p.size() && free; ++q) {
        free = box.min_image(x - p.x[q]).norm() > r + p.r[q];
      }
      if (!free) continue;
      Vec3 v(unit(rng), unit(rng), unit(rng)), w(unit(rng), unit(rng), unit(rng));
      v = g.speed * (2.0 * v - Vec3::Ones());
      w = g.spin * (2.0 * w - Vec3::Ones());
      p.add(x, v, w, r, kDensity);
      break;
    }
  }
  return {box, p};
}

inline ContactParams frictionless_elastic() {
  ContactParams c;
  c.er = 1.0;
  c.mu_p = c.mu_r = c.mu_tw = 0.0;
  c.damping = 0.0;
  return c;
}

inline double mass_of(double r) {
  return kDensity * 4.0 / 3.0 * M_PI * r * r * r;
}

// Brute-force O(N^2) set of touching pairs (i < j) at the current positions.
inline std::vector<std::pair<int, int>> brute_force_touching(const Box& box, const Particles& p) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (box.min_image(p.x[i] - p.x[j]).squaredNorm() < (p.r[i] + p.r[j]) * (p.r[i] + p.r[j]))
        out.emplace_back(static_cast<int>(i), static_cast<int>(j));
  return out;
}

}  // namespace gransweep::testing
