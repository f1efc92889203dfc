// Verlet neighbour list with skin, built from a cell list. It owns the contacts: each
// listed pair (i < j) carries its ContactState, which is carried over by (i, j) when the
// list is rebuilt, so contact history survives rebuilds. The list is rebuilt once any
// particle has moved more than skin/2 since the last build, so no pair outside the list
// can touch before the next rebuild.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/contact_state.hpp"
#include "gransweep/particles.hpp"

namespace gransweep {

// A pair list that would give one particle more than kMaxNeighboursOfOneParticle partners,
// or hold more than kMaxContactsPerParticle pairs per particle on average (run_limits.hpp):
// coincident or deeply overlapping particles, never a packing.
// Thrown while the list is built, before it grows with the square of the particles.
class NeighbourOverflow : public std::runtime_error {
 public:
  NeighbourOverflow(std::int64_t particle, std::size_t partners, std::size_t particles);
  std::int64_t particle() const { return particle_; }  // the first with too many partners

 private:
  std::int64_t particle_;
};

// One record is two cache lines, aligned to them: the contact loop prefetches exactly
// the two lines a touching pair reads and writes (unaligned, a record straddled three).
struct alignas(64) Contact {
  std::int32_t i, j;  // particle indices, i < j; i is "A", j is "B"
  ContactState state;
};
static_assert(sizeof(Contact) == 128, "a contact record is two cache lines");

// The capacity a list of `pairs` contacts is given when it is (re)allocated: a few
// percent to spare, since a rebuild rewrites the list in place and can grow it only
// within its capacity without a second copy. Whoever builds a long list reserves this.
std::size_t contact_list_capacity(std::size_t pairs);

// Sizes an array of one entry per listed pair (or one more) to n: past its capacity it is
// reallocated to contact_list_capacity(n), not to the doubling of std::vector's growth.
template <class Array>
void resize_per_pair(Array& a, std::size_t n) {
  if (n > a.capacity()) a.reserve(contact_list_capacity(n));
  a.resize(n);
}

class NeighborList {
 public:
  explicit NeighborList(double skin_length) : skin_(skin_length) {}

  bool needs_rebuild(const Box& box, const Particles& particles) const;

  // Rebuilds the pair list in place, keeping the state of pairs that stay listed. Peak
  // memory: the list, its growth, and 4 bytes per listed pair for the partners (the
  // list is reallocated only when it outgrows contact_list_capacity). Returns the
  // stored energy-carrying contacts that had to be dropped (always 0 when the skin rule
  // holds; a non-zero count is a bug the caller reports). With `group`, pairs of two
  // non-free (platen) particles are not listed: they move rigidly together.
  std::size_t rebuild(const Box& box, const Particles& particles,
                      const std::vector<std::uint8_t>* group = nullptr);

  // Restores a saved list exactly (checkpoint/resume).
  void restore(std::vector<Contact> contacts, std::vector<Vec3> x_at_build, std::size_t builds,
               std::size_t n_particles);
  const std::vector<Vec3>& x_at_build() const { return x_at_build_; }
  // Hands the list and the build positions over (System::release_state), leaving them empty.
  std::vector<Contact> release_contacts() { return std::exchange(contacts_, {}); }
  std::vector<Vec3> release_x_at_build() { return std::exchange(x_at_build_, {}); }

  std::vector<Contact>& contacts() { return contacts_; }
  const std::vector<Contact>& contacts() const { return contacts_; }

  // The list is sorted by (i, j): the contacts of particle p as "A" (p = i) are
  // [row_offset[p], row_offset[p+1]). Those where p is "B" (p = j) are
  // b_contacts[b_offset[p] .. b_offset[p+1]), in ascending contact order. Forces are
  // summed over the A side in list order, then the B side in this order: a fixed order.
  const std::vector<std::uint32_t>& row_offset() const { return row_offset_; }
  const std::vector<std::uint32_t>& b_offset() const { return b_offset_; }
  const std::vector<std::uint32_t>& b_contacts() const { return b_contacts_; }

  // Compact copies for the contact loop's distance tests, which would otherwise pull a
  // whole Contact record through the cache per listed pair: the B particle of each
  // contact (and its A particle), and whether it touched at the last evaluation.
  // Whoever changes a contact's state.touching updates touching_flags() alongside.
  const std::vector<std::uint32_t>& partners() const { return partner_; }
  const std::vector<std::uint32_t>& owners() const { return owner_; }
  std::vector<std::uint8_t>& touching_flags() { return touching_; }

  double skin() const { return skin_; }
  std::size_t builds() const { return builds_; }

 private:
  // row_offset_, then index_pairs(), from contacts_ (after a restore).
  void index_rows(std::size_t n_particles);
  // partner_, owner_ and touching_ from contacts_.
  void index_pairs();
  // b_offset_ and b_contacts_ from partner_.
  void index_b_side(std::size_t n_particles);

  double skin_;
  std::vector<Contact> contacts_;
  // The partners found by the last rebuild, per chunk of kRebuildChunk particles (each
  // chunk's lists end to end); kept so that later rebuilds allocate nothing.
  static constexpr std::size_t kRebuildChunk = 256;
  std::vector<std::vector<std::int32_t>> chunk_partners_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::uint32_t> row_offset_;
  std::vector<std::uint32_t> b_offset_;
  std::vector<std::uint32_t> b_contacts_;
  std::vector<std::uint32_t> partner_, owner_;
  std::vector<std::uint8_t> touching_;
  std::size_t builds_ = 0;
};

}  // namespace gransweep
