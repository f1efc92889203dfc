// A DEM system: particles in a box, the contact law, velocity-Verlet integration of
// translation and rotation, and the energy ledger. Deterministic: forces are computed
// per contact, then summed per particle in a fixed order, and ledger sums are reduced
// over fixed chunks, so results are bitwise identical for any thread count.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/energy_ledger.hpp"
#include "gransweep/neighbor_list.hpp"
#include "gransweep/particles.hpp"

namespace gransweep {

struct SystemConfig {
  double dt = 0;             // time step (s)
  double skin_length = 0;    // Verlet skin (m)
  double max_overlap = 0.5;  // overlap / smaller radius that fails the run
};

class System {
 public:
  System(const Box& box, Particles particles, const ContactParams& contact,
         const SystemConfig& config);

  // One velocity-Verlet step. Throws NumericalFailure naming step, particle and cause.
  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  const Particles& particles() const { return particles_; }
  const Box& box() const { return box_; }
  const ContactParams& contact() const { return contact_; }
  const EnergyLedger& ledger() const { return ledger_; }
  const NeighborList& neighbors() const { return neighbors_; }
  double dt() const { return config_.dt; }
  std::uint64_t step_count() const { return step_; }
  double time() const { return static_cast<double>(step_) * config_.dt; }

  // Pairs (i < j) in contact (overlap > 0) at the current positions.
  std::vector<std::pair<int, int>> touching_pairs() const;
  std::size_t touching_count() const;

 private:
  template <class Fx>
  void compute_contacts(double spring_dt);
  void evaluate_contacts(double spring_dt);
  void gather_loads();
  void kick(double half_dt);
  void drift();
  void update_ledger(bool initial);
  void check_finite() const;

  Box box_;
  Particles particles_;
  ContactParams contact_;
  SystemConfig config_;
  NeighborList neighbors_;
  EnergyLedger ledger_;
  std::vector<ContactResult> results_;
  std::uint64_t step_ = 0;
  void (System::*contact_kernel_)(double) = nullptr;

  // Per-chunk partial sums of the contact loop (fixed chunks -> deterministic sums).
  struct ChunkSums {
    ModeEnergies work, stored;
    double damped_normal = 0, damped_tangential = 0;
    std::int64_t worst_contact = -1;  // first contact beyond the overlap bound
    double worst_ratio = 0;
  };
  std::vector<ChunkSums> chunks_;
};

}  // namespace gransweep
