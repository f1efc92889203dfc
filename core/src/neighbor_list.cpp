#include "gransweep/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "gransweep/parallel.hpp"
#include "gransweep/run_limits.hpp"

namespace gransweep {
namespace {

// A uniform grid over the box (periodic axes) or over the particles' extent (open axes).
struct CellGrid {
  std::array<int, 3> count{1, 1, 1};
  Vec3 origin = Vec3::Zero();
  Vec3 width = Vec3::Ones();

  int axis_index(int k, double coord) const {
    const int c = static_cast<int>(std::floor((coord - origin[k]) / width[k]));
    return std::clamp(c, 0, count[k] - 1);
  }
  int linear(int a, int b, int c) const { return (c * count[1] + b) * count[0] + a; }
  std::size_t cells() const { return static_cast<std::size_t>(count[0]) * count[1] * count[2]; }
};

CellGrid make_grid(const Box& box, const Particles& p, double cell_size) {
  Vec3 lo, hi;
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[k]) {
      lo[k] = 0;
      hi[k] = box.size[k];
    } else {
      lo[k] = std::numeric_limits<double>::infinity();
      hi[k] = -lo[k];
      for (const auto& x : p.x) {
        lo[k] = std::min(lo[k], x[k]);
        hi[k] = std::max(hi[k], x[k]);
      }
    }
  }
  // Cap the cell count near the particle count so a few far-flung particles on an
  // open axis cannot blow up memory.
  const double max_cells = std::max<double>(64.0, 2.0 * static_cast<double>(p.size()));
  CellGrid g;
  for (;;) {
    double total = 1;
    for (int k = 0; k < 3; ++k) {
      const double span = hi[k] - lo[k];
      g.count[k] = std::max(1, static_cast<int>(std::min(span / cell_size, 1.0e6)));
      g.origin[k] = lo[k];
      g.width[k] = span > 0 ? span / g.count[k] : cell_size;
      total *= g.count[k];
    }
    if (total <= max_cells) return g;
    cell_size *= 1.25;
  }
}

// The distinct cells along one axis that can hold neighbours of a particle in cell c.
int neighbour_cells(const CellGrid& g, const Box& box, int k, int c, std::array<int, 3>& out) {
  const int n = g.count[k];
  if (box.periodic[k]) {
    if (n == 1) return out[0] = 0, 1;
    if (n == 2) return out[0] = 0, out[1] = 1, 2;
    out[0] = (c + n - 1) % n;
    out[1] = c;
    out[2] = (c + 1) % n;
    return 3;
  }
  int m = 0;
  for (int d = -1; d <= 1; ++d) {
    if (c + d >= 0 && c + d < n) out[m++] = c + d;
  }
  return m;
}

}  // namespace

NeighbourOverflow::NeighbourOverflow(std::int64_t particle, std::size_t partners,
                                     std::size_t particles)
    : std::runtime_error(
          "particle " + std::to_string(particle) + " has at least " + std::to_string(partners) +
          " neighbours within the cutoff; the pair list allows " +
          std::to_string(kMaxNeighboursOfOneParticle) + " for one particle and " +
          std::to_string(kMaxContactsPerParticle) + " per particle on average over the " +
          std::to_string(particles) + ": coincident or deeply overlapping particles"),
      particle_(particle) {}

bool NeighborList::needs_rebuild(const Box& box, const Particles& particles) const {
  if (x_at_build_.size() != particles.size()) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  bool moved = false;
  const auto n = static_cast<std::int64_t>(particles.size());
#pragma omp parallel for schedule(static) reduction(|| : moved) if (n > kParallelMin)
  for (std::int64_t p = 0; p < n; ++p) {
    if (box.min_image(particles.x[p] - x_at_build_[p]).squaredNorm() > limit2) moved = true;
  }
  return moved;
}

void NeighborList::restore(std::vector<Contact> contacts, std::vector<Vec3> x_at_build,
                           std::size_t builds, std::size_t n_particles) {
  contacts_ = std::move(contacts);
  x_at_build_ = std::move(x_at_build);
  builds_ = builds;
  index_rows(n_particles);
  index_b_side(n_particles);
}

std::size_t NeighborList::rebuild(const Box& box, const Particles& particles,
                                  const std::vector<std::uint8_t>* group) {
  const std::size_t n = particles.size();
  const double r_max = *std::max_element(particles.r.begin(), particles.r.end());
  const CellGrid grid = make_grid(box, particles, 2.0 * r_max + skin_);

  // Counting sort of particles into cells; within a cell, ascending particle index.
  std::vector<int> cell_of(n);
  std::vector<std::uint32_t> cell_start(grid.cells() + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3& x = particles.x[p];
    cell_of[p] =
        grid.linear(grid.axis_index(0, x[0]), grid.axis_index(1, x[1]), grid.axis_index(2, x[2]));
    ++cell_start[cell_of[p] + 1];
  }
  for (std::size_t c = 0; c < grid.cells(); ++c) cell_start[c + 1] += cell_start[c];
  std::vector<std::uint32_t> cell_items(n);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t p = 0; p < n; ++p)
      cell_items[fill[cell_of[p]]++] = static_cast<std::uint32_t>(p);
  }

  // Neighbours j > i of each particle, sorted, found independently per particle and
  // written chunk by chunk (kRebuildChunk particles): each chunk's partner lists lie end
  // to end in one buffer, kept from build to build, so after the first few no allocation
  // is left and the partners cost 4 bytes per pair. Bounded: past
  // kMaxNeighboursOfOneParticle partners of one particle, or kMaxContactsPerParticle
  // pairs per particle in all, the build stops (coincident particles would otherwise
  // list every pair).
  const std::size_t chunks = (n + kRebuildChunk - 1) / kRebuildChunk;
  chunk_partners_.resize(chunks);
  std::vector<std::uint32_t> row(n + 1, 0);  // partner counts first, then row offsets
  const std::size_t budget = static_cast<std::size_t>(kMaxContactsPerParticle) * (n + 1);
  std::atomic<std::size_t> listed{0};
  std::atomic<bool> overflow{false};
#pragma omp parallel for schedule(dynamic, 1) if (n > kParallelMin)
  for (std::int64_t chunk = 0; chunk < static_cast<std::int64_t>(chunks); ++chunk) {
    auto& mine = chunk_partners_[chunk];
    mine.clear();
    const std::size_t first = static_cast<std::size_t>(chunk) * kRebuildChunk;
    const std::size_t last = std::min(n, first + kRebuildChunk);
    for (std::size_t i = first; i < last && !overflow.load(std::memory_order_relaxed); ++i) {
      const Vec3& xi = particles.x[i];
      const bool i_free = group == nullptr || (*group)[i] == 0;
      std::array<std::array<int, 3>, 3> near;
      std::array<int, 3> count;
      for (int k = 0; k < 3; ++k)
        count[k] = neighbour_cells(grid, box, k, grid.axis_index(k, xi[k]), near[k]);
      const std::size_t start = mine.size();
      // False as soon as this particle alone has more partners than any sphere can have.
      auto collect = [&] {
        for (int c = 0; c < count[2]; ++c)
          for (int b = 0; b < count[1]; ++b)
            for (int a = 0; a < count[0]; ++a) {
              const int cell = grid.linear(near[0][a], near[1][b], near[2][c]);
              for (std::uint32_t q = cell_start[cell]; q < cell_start[cell + 1]; ++q) {
                const std::int32_t j = static_cast<std::int32_t>(cell_items[q]);
                if (j <= static_cast<std::int64_t>(i) || (!i_free && (*group)[j] != 0)) continue;
                const double cutoff = particles.r[i] + particles.r[j] + skin_;
                if (box.min_image(xi - particles.x[j]).squaredNorm() < cutoff * cutoff) {
                  mine.push_back(j);
                  if (mine.size() - start > static_cast<std::size_t>(kMaxNeighboursOfOneParticle))
                    return false;
                }
              }
            }
        return true;
      };
      if (!collect()) overflow.store(true, std::memory_order_relaxed);
      std::sort(mine.begin() + static_cast<std::ptrdiff_t>(start), mine.end());
      row[i + 1] = static_cast<std::uint32_t>(mine.size() - start);
    }
    if (listed.fetch_add(mine.size(), std::memory_order_relaxed) + mine.size() > budget)
      overflow.store(true, std::memory_order_relaxed);
  }
  if (overflow.load()) {
    // A particle listed with more partners than the average allows (one exists, since
    // the total passed n times that).
    for (std::size_t i = 0; i < n; ++i) {
      if (row[i + 1] > static_cast<std::size_t>(kMaxContactsPerParticle))
        throw NeighbourOverflow(static_cast<std::int64_t>(i), row[i + 1], n);
    }
    throw NeighbourOverflow(0, row[1], n);
  }
  for (std::size_t i = 0; i < n; ++i) row[i + 1] += row[i];
  const std::size_t pairs = row[n];
  // The sorted partners of particle i.
  const auto partners_of = [&](std::size_t i) {
    const std::size_t chunk = i / kRebuildChunk;
    return chunk_partners_[chunk].data() + (row[i] - row[chunk * kRebuildChunk]);
  };

  // The new list in (i, j) order, in place: no second list, so a rebuild needs no more
  // memory than the list it leaves. First the pairs that stay listed move down to the
  // front, in order (each row merged with its sorted partners), then, from the back,
  // every record moves up to its new place and the new pairs get a fresh state. Both
  // passes only ever write where nothing unread is left.
  const bool old_rows = row_offset_.size() == n + 1;
  std::size_t kept = 0, dropped_with_load = 0;
  for (std::size_t i = 0; old_rows && i < n; ++i) {
    const std::int32_t* p = partners_of(i);
    const std::int32_t* const p_end = p + (row[i + 1] - row[i]);
    for (std::uint32_t old = row_offset_[i]; old < row_offset_[i + 1]; ++old) {
      const std::int32_t j = contacts_[old].j;
      while (p < p_end && *p < j) ++p;
      if (p < p_end && *p == j) {
        if (kept != old) contacts_[kept] = contacts_[old];
        ++kept;
      } else if (contacts_[old].state.touching) {
        ++dropped_with_load;
      }
    }
  }
  contacts_.resize(kept);
  resize_per_pair(contacts_, pairs);
  std::size_t carried = kept;  // the moved-down records not yet placed: [0, carried)
  for (std::size_t i = n; i-- > 0;) {
    const std::int32_t* p = partners_of(i);
    for (std::size_t c = row[i + 1]; c-- > row[i];) {
      const std::int32_t j = p[c - row[i]];
      if (carried > 0 && contacts_[carried - 1].i == static_cast<std::int32_t>(i) &&
          contacts_[carried - 1].j == j) {
        --carried;
        if (c != carried) contacts_[c] = contacts_[carried];
      } else {
        contacts_[c] = Contact{static_cast<std::int32_t>(i), j, ContactState{}};
      }
    }
  }
  row_offset_ = std::move(row);
  index_pairs();
  x_at_build_ = particles.x;
  index_b_side(n);
  ++builds_;
  return dropped_with_load;
}

std::size_t contact_list_capacity(std::size_t pairs) {
  return pairs + pairs / 32 + 64;
}

void NeighborList::index_rows(std::size_t n_particles) {
  row_offset_.assign(n_particles + 1, 0);
  for (const auto& c : contacts_) ++row_offset_[c.i + 1];
  for (std::size_t p = 0; p < n_particles; ++p) row_offset_[p + 1] += row_offset_[p];
  index_pairs();
}

void NeighborList::index_pairs() {
  const auto pairs = static_cast<std::int64_t>(contacts_.size());
  resize_per_pair(partner_, contacts_.size());
  resize_per_pair(owner_, contacts_.size());
  resize_per_pair(touching_, contacts_.size());
#pragma omp parallel for schedule(static) if (pairs > kParallelMin)
  for (std::int64_t c = 0; c < pairs; ++c) {
    partner_[c] = static_cast<std::uint32_t>(contacts_[c].j);
    owner_[c] = static_cast<std::uint32_t>(contacts_[c].i);
    touching_[c] = contacts_[c].state.touching ? 1 : 0;
  }
}

void NeighborList::index_b_side(std::size_t n_particles) {
  b_offset_.assign(n_particles + 1, 0);
  for (const std::uint32_t j : partner_) ++b_offset_[j + 1];
  for (std::size_t p = 0; p < n_particles; ++p) b_offset_[p + 1] += b_offset_[p];
  resize_per_pair(b_contacts_, b_offset_.back());
  std::vector<std::uint32_t> fill(b_offset_.begin(), b_offset_.end() - 1);
  for (std::uint32_t c = 0; c < partner_.size(); ++c) b_contacts_[fill[partner_[c]]++] = c;
}

}  // namespace gransweep
