// Particle numberings along a Morton (Z-order) curve, so that particles in contact are
// close in memory (in random order, fetching a contact's partner particle was the contact
// loop's largest cost), and a whole state renumbered by one.
#pragma once

#include <cstdint>
#include <vector>

#include "gransweep/system_state.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

// The particle indices in the order of the Morton key of their cell (cells of size
// `cell` from `origin`; coordinates below it count as cell 0), ties by index: order[q]
// is the particle that becomes particle q. Deterministic.
std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& x, double cell,
                                         const Vec3& origin = Vec3::Zero());

// Every per-particle array of p with particle order[q] as particle q.
Particles permuted(const Particles& p, const std::vector<std::uint32_t>& order);

// The same physical state with particle order[q] numbered q: every per-particle array
// permuted; every contact joined to its particles' new numbers, with A and B exchanged
// (exchanged_a_b) where the new numbers would put A after B, in list order (i < j,
// sorted by (i, j)). A step of it sees the same overlaps and forces, summed in another
// order (so it agrees to round-off, not bitwise).
SystemState renumbered(const SystemState& s, const std::vector<std::uint32_t>& order);

}  // namespace gransweep
