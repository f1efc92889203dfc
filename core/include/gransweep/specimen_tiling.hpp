// A larger specimen made of copies of a saved one, side by side along its periodic axes,
// so a benchmark of a million spheres starts from a consolidated state in seconds.
//
// The copy is the same physical state, repeated: every particle (free and platen alike)
// once per tile, its position shifted by whole box lengths; the box lengths multiplied;
// every contact once per tile, with its full history, joined to the copy of its partner
// that its minimum image points to (across a tile face, that is the neighbouring tile's).
// A step of the tiled state therefore sees exactly the overlaps and forces of the
// original, tile by tile, up to the order in which each particle's forces are summed.
#pragma once

#include <array>
#include <stdexcept>

#include "gransweep/contact_state.hpp"
#include "gransweep/system_state.hpp"

namespace gransweep {

// Copies along each axis (1 = unchanged). More than one copy needs a periodic axis.
using TileCounts = std::array<int, 3>;

// Particle index of copy `tile` of particle p: tile-major, tile = tx + nx (ty + ny tz),
// so tile 0 is the original numbering and each tile keeps its spatial (Morton) order.
//
// Contacts keep their list order rule (i < j, sorted by (i, j)). A contact whose copy
// would have A after B is stored with A and B exchanged (exchanged_a_b).
//
// The energy ledger is extensive: each of its sums is multiplied by the number of tiles
// (its relative balance error is unchanged). The step count is kept.
SystemState tile_specimen(const SystemState& s, const TileCounts& counts);

// The history seen from B: its vectors are loads on A (tangential and damping force,
// rolling moment), so they change sign; its scalars do not (overlaps, normal forces, and
// the twisting moment, which is taken about the normal n: both flip).
ContactState exchanged_a_b(const ContactState& c);

// A contact of `source` under new particle numbers (i < j), exchanged where its A became
// the larger number; in_list_order turns a list of them into the list order (sorted by
// (i, j)), with each state copied from source and exchanged where marked.
struct ContactCopy {
  std::int32_t i, j;
  std::uint32_t source;
  bool exchanged;
};
std::vector<Contact> in_list_order(std::vector<ContactCopy> copies, std::size_t particles,
                                   const std::vector<Contact>& source);

}  // namespace gransweep
