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

// The same parts by reference, for writing a System's state to a file without copying it
// (a copy would add the contact list and the particles to a checkpoint's peak memory).
struct SystemStateView {
  const Box& box;
  const Particles& particles;
  const std::vector<std::uint8_t>& group;
  const std::vector<Contact>& contacts;
  const std::vector<Vec3>& x_at_build;
  std::uint64_t neighbor_builds;
  const EnergyLedger& ledger;
  std::uint64_t step;

  SystemStateView(const SystemState& s)  // NOLINT: a state is viewed where a view is asked
      : box(s.box),
        particles(s.particles),
        group(s.group),
        contacts(s.contacts),
        x_at_build(s.x_at_build),
        neighbor_builds(s.neighbor_builds),
        ledger(s.ledger),
        step(s.step) {}
  SystemStateView(const Box& b, const Particles& p, const std::vector<std::uint8_t>& g,
                  const std::vector<Contact>& c, const std::vector<Vec3>& xb, std::uint64_t builds,
                  const EnergyLedger& l, std::uint64_t st)
      : box(b),
        particles(p),
        group(g),
        contacts(c),
        x_at_build(xb),
        neighbor_builds(builds),
        ledger(l),
        step(st) {}
};

// A state of its own, copied from a view.
inline SystemState copy_of(const SystemStateView& v) {
  return SystemState{v.box,        v.particles,       v.group,  v.contacts,
                     v.x_at_build, v.neighbor_builds, v.ledger, v.step};
}

}  // namespace gransweep
