#include "gransweep/specimen_tiling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace gransweep {
namespace {

// The ledger's sums, all extensive: scaled below.
static_assert(sizeof(EnergyLedger) == (11 + 3 * kModeCount) * sizeof(double),
              "tile_specimen scales each sum of EnergyLedger: add the new one");

struct Tiling {
  TileCounts counts;
  std::size_t tiles = 1;

  std::array<int, 3> coords(std::size_t tile) const {
    const int tx = static_cast<int>(tile % counts[0]);
    const int ty = static_cast<int>(tile / counts[0] % counts[1]);
    const int tz = static_cast<int>(tile / (counts[0] * counts[1]));
    return {tx, ty, tz};
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return static_cast<std::size_t>(c[0] + counts[0] * (c[1] + counts[1] * c[2]));
  }
};

Tiling checked_tiling(const SystemState& s, const TileCounts& counts) {
  Tiling t{counts};
  for (int k = 0; k < 3; ++k) {
    const std::string axis(1, "xyz"[k]);
    if (counts[k] < 1 || counts[k] > 1024)
      throw std::invalid_argument("tile count along " + axis + " must be in [1, 1024], not " +
                                  std::to_string(counts[k]));
    if (counts[k] > 1 && !s.box.periodic[k])
      throw std::invalid_argument("cannot tile along " + axis +
                                  ": the specimen's box is not periodic there");
    t.tiles *= static_cast<std::size_t>(counts[k]);
  }
  if (s.particles.size() * t.tiles >
      static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("tiled specimen would have more than 2^31 - 1 particles");
  return t;
}

template <class T>
std::vector<T> repeated(const std::vector<T>& v, std::size_t tiles) {
  std::vector<T> out;
  out.reserve(v.size() * tiles);
  for (std::size_t t = 0; t < tiles; ++t) out.insert(out.end(), v.begin(), v.end());
  return out;
}

Particles tiled_particles(const Particles& p, const std::vector<Vec3>& x, const Box& box,
                          const Box& tiled_box, const Tiling& tiling) {
  Particles out;
  const std::size_t tiles = tiling.tiles;
  Particles::for_each_array(out, p,
                            [&](auto& to, const auto& from) { to = repeated(from, tiles); });
  // Positions: each copy shifted by whole box lengths.
  out.x.clear();
  for (std::size_t t = 0; t < tiles; ++t) {
    const auto c = tiling.coords(t);
    const Vec3 shift(c[0] * box.size[0], c[1] * box.size[1], c[2] * box.size[2]);
    for (const Vec3& xp : x) {
      Vec3 moved = xp + shift;
      tiled_box.wrap(moved);  // only round-off at the far faces can put it outside
      out.x.push_back(moved);
    }
  }
  return out;
}

// Each contact once per tile: A's copy in that tile, B's copy in the tile its minimum
// image lies in; in (i, j) order, as the neighbour list keeps them.
std::vector<Contact> tiled_contacts(const std::vector<Contact>& contacts,
                                    const std::vector<Vec3>& x, const Box& box,
                                    const Tiling& tiling) {
  const std::size_t n = x.size();
  // Box lengths from A's copy to B's nearest one, per contact and axis (-1, 0 or 1).
  std::vector<std::array<int, 3>> image(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const Vec3 d = x[contacts[c].j] - x[contacts[c].i];
    const Vec3 nearest = box.min_image(d);
    for (int k = 0; k < 3; ++k)
      image[c][k] =
          box.periodic[k] ? static_cast<int>(std::lround((nearest[k] - d[k]) / box.size[k])) : 0;
  }
  std::vector<ContactCopy> copies;
  copies.reserve(contacts.size() * tiling.tiles);
  for (std::size_t t = 0; t < tiling.tiles; ++t) {
    const auto at = tiling.coords(t);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      std::array<int, 3> partner_tile{};
      for (int k = 0; k < 3; ++k)
        partner_tile[k] =
            ((at[k] + image[c][k]) % tiling.counts[k] + tiling.counts[k]) % tiling.counts[k];
      const auto a = static_cast<std::int32_t>(t * n + static_cast<std::size_t>(contacts[c].i));
      const auto b = static_cast<std::int32_t>(tiling.index(partner_tile) * n +
                                               static_cast<std::size_t>(contacts[c].j));
      const auto source = static_cast<std::uint32_t>(c);
      copies.push_back(a < b ? ContactCopy{a, b, source, false} : ContactCopy{b, a, source, true});
    }
  }
  return in_list_order(std::move(copies), n * tiling.tiles, contacts);
}

// Positions at the last build, each next to its particle's copy: the displacement since
// the build must stay small in the tiled box too, also for a particle that has crossed a
// face of the original box since then.
std::vector<Vec3> tiled_build_positions(const std::vector<Vec3>& at_build,
                                        const std::vector<Vec3>& x, const Box& box,
                                        const std::vector<Vec3>& tiled_x) {
  if (at_build.size() != x.size()) return {};  // never built: the first step builds
  std::vector<Vec3> out(tiled_x.size());
  for (std::size_t q = 0; q < tiled_x.size(); ++q) {
    const std::size_t p = q % x.size();
    out[q] = tiled_x[q] + box.min_image(at_build[p] - x[p]);
  }
  return out;
}

EnergyLedger scaled(EnergyLedger e, double k) {
  for (double* sum :
       {&e.work_in, &e.work_gravity, &e.kinetic_initial, &e.kinetic_translational,
        &e.kinetic_rotational, &e.damped_normal, &e.damped_tangential, &e.normal_loading_work,
        &e.tangential_limit_work, &e.max_abs_residual, &e.max_scale})
    *sum *= k;
  for (ModeEnergies* modes : {&e.stored_initial, &e.stored, &e.contact_work})
    for (std::size_t m = 0; m < kModeCount; ++m) (*modes)[m] *= k;
  return e;
}

}  // namespace

ContactState exchanged_a_b(const ContactState& c) {
  ContactState out = c;
#define GRANSWEEP_EXCHANGE_scalar(name)
#define GRANSWEEP_EXCHANGE_vector(name) out.name = -c.name;
#define GRANSWEEP_EXCHANGE(kind, name) GRANSWEEP_EXCHANGE_##kind(name)
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_EXCHANGE)
#undef GRANSWEEP_EXCHANGE
#undef GRANSWEEP_EXCHANGE_vector
#undef GRANSWEEP_EXCHANGE_scalar
  return out;
}

// Placed row by row (a counting sort on i, then each row's few partners sorted), which for
// millions of contacts takes a fraction of what sorting the records themselves would.
std::vector<Contact> in_list_order(std::vector<ContactCopy> copies, std::size_t particles,
                                   const std::vector<Contact>& source) {
  std::vector<std::size_t> row(particles + 1, 0);
  for (const ContactCopy& c : copies) ++row[static_cast<std::size_t>(c.i) + 1];
  for (std::size_t p = 1; p < row.size(); ++p) row[p] += row[p - 1];
  std::vector<ContactCopy> ordered(copies.size());
  std::vector<std::size_t> fill(row.begin(), row.end() - 1);
  for (const ContactCopy& c : copies) ordered[fill[static_cast<std::size_t>(c.i)]++] = c;
  copies = {};
  std::vector<Contact> out;
  out.reserve(contact_list_capacity(ordered.size()));
  for (std::size_t p = 0; p + 1 < row.size(); ++p) {
    const auto first = ordered.begin() + static_cast<std::ptrdiff_t>(row[p]);
    const auto last = ordered.begin() + static_cast<std::ptrdiff_t>(row[p + 1]);
    std::sort(first, last, [](const ContactCopy& l, const ContactCopy& r) { return l.j < r.j; });
    for (auto c = first; c != last; ++c) {
      const ContactState& state = source[c->source].state;
      out.push_back(Contact{c->i, c->j, c->exchanged ? exchanged_a_b(state) : state});
    }
  }
  return out;
}

SystemState tile_specimen(const SystemState& s, const TileCounts& counts) {
  const Tiling tiling = checked_tiling(s, counts);
  // The original positions in [0, L): copy t then lies in tile t of the new box.
  std::vector<Vec3> x = s.particles.x;
  for (Vec3& xp : x) s.box.wrap(xp);

  SystemState out;
  out.box = s.box;
  for (int k = 0; k < 3; ++k) out.box.size[k] *= counts[k];
  out.particles = tiled_particles(s.particles, x, s.box, out.box, tiling);
  out.group = repeated(s.group, tiling.tiles);
  out.contacts = tiled_contacts(s.contacts, x, s.box, tiling);
  out.x_at_build = tiled_build_positions(s.x_at_build, x, s.box, out.particles.x);
  out.neighbor_builds = s.neighbor_builds;
  out.ledger = scaled(s.ledger, static_cast<double>(tiling.tiles));
  out.step = s.step;
  return out;
}

}  // namespace gransweep
