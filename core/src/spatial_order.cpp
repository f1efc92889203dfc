#include "gransweep/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "gransweep/specimen_tiling.hpp"

namespace gransweep {
namespace {

// Spreads the low 21 bits of v to every third bit (for a 63-bit Morton key).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

template <class T>
std::vector<T> permuted(const std::vector<T>& from, const std::vector<std::uint32_t>& order) {
  if (from.empty()) return {};
  std::vector<T> to(order.size());
  for (std::size_t q = 0; q < order.size(); ++q) to[q] = from[order[q]];
  return to;
}

}  // namespace

Particles permuted(const Particles& p, const std::vector<std::uint32_t>& order) {
  Particles out;
  Particles::for_each_array(out, p,
                            [&](auto& to, const auto& from) { to = permuted(from, order); });
  return out;
}

std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& x, double cell,
                                         const Vec3& origin) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(x.size());
  for (std::uint32_t q = 0; q < x.size(); ++q) {
    std::uint64_t key = 0;
    for (int k = 0; k < 3; ++k) {
      const auto c =
          static_cast<std::uint64_t>(std::max(0.0, std::floor((x[q][k] - origin[k]) / cell)));
      key |= spread_bits(c) << k;
    }
    keyed[q] = {key, q};
  }
  std::sort(keyed.begin(), keyed.end());  // ties broken by index: deterministic
  std::vector<std::uint32_t> order(x.size());
  for (std::size_t q = 0; q < keyed.size(); ++q) order[q] = keyed[q].second;
  return order;
}

SystemState renumbered(const SystemState& s, const std::vector<std::uint32_t>& order) {
  const std::size_t n = s.particles.size();
  if (order.size() != n) throw std::invalid_argument("renumbered: order is not one per particle");
  std::vector<std::uint32_t> new_index(n, static_cast<std::uint32_t>(n));
  for (std::size_t q = 0; q < n; ++q) {
    if (order[q] >= n || new_index[order[q]] != n)
      throw std::invalid_argument("renumbered: order is not a permutation");
    new_index[order[q]] = static_cast<std::uint32_t>(q);
  }
  SystemState out;
  out.box = s.box;
  out.particles = permuted(s.particles, order);
  out.group = permuted(s.group, order);
  out.x_at_build = s.x_at_build.size() == n ? permuted(s.x_at_build, order) : s.x_at_build;
  std::vector<ContactCopy> copies(s.contacts.size());
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    const auto a = static_cast<std::int32_t>(new_index[s.contacts[c].i]);
    const auto b = static_cast<std::int32_t>(new_index[s.contacts[c].j]);
    const auto source = static_cast<std::uint32_t>(c);
    copies[c] = a < b ? ContactCopy{a, b, source, false} : ContactCopy{b, a, source, true};
  }
  out.contacts = in_list_order(std::move(copies), n, s.contacts);
  out.neighbor_builds = s.neighbor_builds;
  out.ledger = s.ledger;
  out.step = s.step;
  return out;
}

}  // namespace gransweep
