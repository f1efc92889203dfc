// Everything that decides a System's future, for checkpoints and saved specimens.
// Restoring it gives a run that continues bitwise identical to one never interrupted.
#pragma once

#include <cstdint>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/energy_ledger.hpp"
#include "gransweep/neighbor_list.hpp"
#include "gransweep/particles.hpp"

namespace gransweep {

// Particle groups: free particles are integrated; platen particles move rigidly with
// their platen (docs/physics.md, section 7: bottom-most layer fixed, top-most layer driven).
enum class Group : std::uint8_t { kFree = 0, kBottomPlaten = 1, kTopPlaten = 2 };

struct SystemState {
  Box box;
  Particles particles;              // x, v, w, f, t, r, m, inertia (and inverses)
  std::vector<std::uint8_t> group;  // Group per particle
  std::vector<Contact> contacts;    // the neighbour list with every contact's history
  std::vector<Vec3> x_at_build;     // positions at the last neighbour build
  std::uint64_t neighbor_builds = 0;
  EnergyLedger ledger;
  std::uint64_t step = 0;
};

}  // namespace gransweep
