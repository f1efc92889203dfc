// The simulation box. Each axis is periodic or open, as the scene says.
//
// Periodic axis: positions are wrapped into [0, L) and pair vectors use the minimum
// image, so the axis length must exceed twice the largest neighbour cutoff.
// Open axis: nothing is wrapped and there are no walls; particles may leave [0, L)
// freely, and the neighbour grid spans wherever the particles are. L is then only the
// nominal extent used to report the box volume.
#pragma once

#include <array>
#include <cmath>

#include "gransweep/vec.hpp"

namespace gransweep {

struct Box {
  Vec3 size{1, 1, 1};
  std::array<bool, 3> periodic{true, true, true};

  // Shortest vector equivalent to d under the periodic axes.
  Vec3 min_image(Vec3 d) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) d[k] -= size[k] * std::nearbyint(d[k] / size[k]);
    }
    return d;
  }

  // Maps x into [0, L) along the periodic axes.
  void wrap(Vec3& x) const {
    for (int k = 0; k < 3; ++k) {
      // Most calls find x inside already: no division then.
      if (!periodic[k] || (x[k] >= 0 && x[k] < size[k])) continue;
      x[k] -= size[k] * std::floor(x[k] / size[k]);
      // Round-off at the ends: x just below L has x / L == 1, which leaves a tiny
      // negative x (exactly so with FMA); x just below 0 comes back as x == L.
      if (x[k] < 0) x[k] += size[k];
      if (x[k] >= size[k]) x[k] -= size[k];
    }
  }

  double volume() const { return size[0] * size[1] * size[2]; }
};

// Box::min_image for a hot loop: the inverse lengths computed once, a multiply where
// min_image divides, and no branch (an open axis has length and inverse 0 here, which
// leaves d as it is). The image chosen is the same except at exact half-box ties.
struct MinImage {
  explicit MinImage(const Box& box) {
    for (int k = 0; k < 3; ++k) {
      size[k] = box.periodic[k] ? box.size[k] : 0.0;
      inv[k] = box.periodic[k] ? 1.0 / box.size[k] : 0.0;
    }
  }
  Vec3 operator()(Vec3 d) const {
    for (int k = 0; k < 3; ++k) d[k] = along(k, d[k]);
    return d;
  }
  // One component of the minimum image, along axis k, for a double or a pack of lanes.
  template <class T>
  T along(int k, const T& d) const {
    using std::nearbyint;  // and, by argument lookup, the lanes' own
    return d - T(size[k]) * nearbyint(d * T(inv[k]));
  }
  Vec3 size, inv;
};

}  // namespace gransweep
