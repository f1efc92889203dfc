// A DEM system: particles in a box, the contact law, velocity-Verlet integration of
// translation and rotation, and the energy ledger. Deterministic: forces are computed
// per contact, then summed per particle in a fixed order, and ledger sums are reduced
// over fixed chunks, so results are bitwise identical for any thread count.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/energy_ledger.hpp"
#include "gransweep/neighbor_list.hpp"
#include "gransweep/parallel.hpp"
#include "gransweep/particles.hpp"
#include "gransweep/system_state.hpp"

namespace gransweep {

struct SystemConfig {
  double dt = 0;             // time step (s)
  double skin_length = 0;    // Verlet skin (m)
  double max_overlap = 0.5;  // overlap / smaller radius that fails the run
  // Per-contact work and stored energy (the ledger's contact terms). Off, the contact
  // law is the instantiation without them and the ledger reports kinetic energy only.
  bool energy_ledger = true;
};

// Wall time spent in each part of step() since timing was switched on (seconds).
struct StepPhaseTimes {
  double integrate = 0;  // first half kick, drift, packing, platen power
  double neighbor = 0;   // rebuild test and rebuilds
  double contacts = 0;   // the contact law over the pair list
  double gather = 0;     // summing B-side loads per particle, with the second half kick
  double ledger = 0;     // kinetic energy and ledger sums
  // Thread-seconds spent waiting at the ends of parallel loops for the busiest thread.
  double thread_idle = 0;
};

// Counts of the contacts that touch now.
struct ContactCounts {
  std::size_t free_free = 0;    // between two free particles
  std::size_t free_platen = 0;  // between a free and a platen particle
  std::size_t sliding = 0;      // at their Coulomb limit
  double mean_force = 0;        // mean |contact force| (N)
};

class System {
 public:
  // Every particle free.
  System(const Box& box, Particles particles, const ContactParams& contact,
         const SystemConfig& config);
  // Particles with groups (Group): platen particles are not integrated; they move with
  // the velocity the driver sets (set_group_velocity) and the work their contacts take
  // from them is the boundary work W_in.
  System(const Box& box, Particles particles, std::vector<std::uint8_t> group,
         const ContactParams& contact, const SystemConfig& config);
  // Continues exactly from a saved state (checkpoint or specimen).
  System(SystemState state, const ContactParams& contact, const SystemConfig& config);

  SystemState export_state() const;
  // The same state by reference, valid until the System next changes (checkpoints).
  SystemStateView state_view() const;
  // The state moved out, with no copy (the end of a preparation); the System is spent.
  SystemState release_state() &&;

  // One velocity-Verlet step. Throws NumericalFailure naming step, particle and cause.
  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  // Cundall local damping (preparation only): each free particle's force and torque
  // components are reduced by alpha |F_k| in the direction of its velocity. 0 = off,
  // and off costs nothing. Its energy is not part of the ledger.
  void set_local_damping(double alpha) { local_damping_ = alpha; }

  // Uniform gravity on the free particles (m/s^2); zero (the default) costs nothing.
  // Its work is the ledger's work_gravity.
  void set_gravity(const Vec3& g);

  // Prescribed velocity (and zero spin) of every particle of a platen group.
  void set_group_velocity(Group g, const Vec3& v);
  // Total contact force on a group's particles from the current step.
  Vec3 group_force(Group g) const;
  const std::vector<std::uint32_t>& group_members(Group g) const;

  // Affine rescaling of one axis (positions and box length), for consolidation in a
  // periodic box.
  void scale_axis(int axis, double factor);
  // The cut that turns a periodic consolidation into a sheared layer: assigns particle
  // groups and makes the axis open. Contacts keep their history; the ledger restarts.
  void open_axis_with_platens(int axis, std::vector<std::uint8_t> group);
  // Starts a new phase (e.g. shear after preparation, with other contact parameters):
  // loads re-evaluated without advancing the springs, ledger restarted from here.
  void restart_phase();

  // sum over touching contacts of l (x_A - x_B) outer f_A; divide by volume for stress.
  // With virial tracking on it is summed in the contact loop of every step (for a
  // stress servo); otherwise computed from the contact states when asked.
  Eigen::Matrix3d contact_virial() const;
  void set_virial_tracking(bool on);
  // Per-particle stress sigma^p = 1/V_p sum_c r^c outer f^c (paper eq. 16).
  std::vector<Eigen::Matrix3d> particle_stresses() const;
  ContactCounts contact_counts() const;
  // Touching contacts with a particle of group g.
  std::size_t group_contact_count(Group g) const;
  // mean |net force| over free particles, for the unbalanced-force criterion.
  double mean_free_net_force() const;

  // Per-phase wall times for benchmarks; off by default (then no clock is read).
  void set_phase_timing(bool on) { timing_ = on; }
  const StepPhaseTimes& phase_times() const { return phase_times_; }

  const Particles& particles() const { return particles_; }
  const std::vector<std::uint8_t>& groups() const { return group_; }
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

  // The contact kernels of one composition of contact models, one per combination of
  // effects (system_contacts_impl.hpp); instantiated for the compositions the build
  // compiles (compiled_contact_models.hpp).
  static constexpr std::size_t kKernelVariants = 32;
  using KernelTable = std::array<void (System::*)(double), kKernelVariants>;
  template <class Model>
  static KernelTable kernels_of();

 private:
  template <class Fx, bool kVirial>
  void compute_contacts(double spring_dt);
  void evaluate_contacts(double spring_dt);
  void gather_loads();  // B-side loads into f and t, without a kick (phase starts)
  // The per-particle work of a step, in two passes (parallel regions), each reading a
  // particle's arrays once: at 17,500 spheres a step streams more than the cache holds,
  // so every extra pass over the particles costs its bytes again from memory.
  // First: half kick, drift, gravity work, and the packed copies the contact loop reads;
  // returns whether the list must be rebuilt.
  struct KickArrays;
  template <bool kGravity>
  bool kick_drift(double half_dt);
  // Second: B-side loads, local damping, half kick, finiteness check, kinetic energy
  // (into kinetic_chunks_).
  template <bool kGravity, bool kDamping>
  void gather_kick_measure(double half_dt);
  void measure_kinetic();  // kinetic_chunks_ without a kick (phase starts)
  void update_ledger(bool initial);
  [[noreturn]] void report_non_finite() const;
  // The neighbour list rebuilt; a list past its bound is a numerical failure at this step.
  std::size_t rebuild_neighbours();
  // A ledger that overflowed (a speed whose square is beyond double precision) is a
  // numerical failure naming the fastest particle.
  void check_ledger_finite() const;
  void index_groups();
  void select_kernel();
  double platen_power_sum() const;  // sum over platen particles of f . v

  Box box_;
  Particles particles_;
  std::vector<std::uint8_t> group_;
  std::vector<std::uint32_t> members_[3];  // particle indices per Group
  double local_damping_ = 0;
  Vec3 gravity_ = Vec3::Zero();
  bool has_gravity_ = false;
  // Per particle chunk, this step: work of gravity, kinetic energy (translation, rotation).
  std::vector<double> gravity_work_chunks_;
  std::vector<std::pair<double, double>> kinetic_chunks_;
  ContactParams contact_;
  SystemConfig config_;
  NeighborList neighbors_;
  EnergyLedger ledger_;
  // Loads of each listed contact on its B particle, summed in gather_loads; the A side
  // is summed in the contact loop itself. Entry 1 + c is contact c's, written only while
  // it touches; entry 0 stays zero and is what the pairs apart read (no branch).
  struct BSideLoad {
    Vec3 force, torque;
  };
  std::vector<BSideLoad> b_loads_;
  // What the contact loop reads of a particle, packed (see compute_contacts): position
  // and radius for every listed pair's distance test, motion for the touching ones.
  struct alignas(32) PackedPosition {  // one run of 4 doubles for the distance tests
    Vec3 x;
    double r;
  };
  static_assert(offsetof(PackedPosition, r) == 24 && sizeof(PackedPosition) == 32);
  struct alignas(64) PackedMotion {  // two runs of 4 doubles for the contact loop
    Vec3 v;
    double m;
    Vec3 w;
    double unused = 0;
  };
  static_assert(offsetof(PackedMotion, m) == 24 && offsetof(PackedMotion, w) == 32 &&
                offsetof(PackedMotion, unused) == 56);
  std::vector<PackedPosition> packed_position_;
  std::vector<PackedMotion> packed_motion_;
  // The packed copies hold the current particles: step() sets it after kick_drift wrote
  // them, and the contact loop clears it (any other caller packs first).
  bool packed_current_ = false;
  bool track_virial_ = false;
  bool virial_in_chunks_ = false;  // the last contact loop summed the virial
  std::uint64_t step_ = 0;
  void (System::*contact_kernel_)(double) = nullptr;
  // The contact force and branch of contact c from its state (positions as evaluated).
  struct ContactGeometry {
    Vec3 d, n;
    double delta;
  };
  ContactGeometry geometry(const Contact& k) const;
  bool timing_ = false;
  StepPhaseTimes phase_times_;

  // Per-chunk partial sums of the contact loop (fixed chunks -> deterministic sums).
  struct ChunkSums {
    ModeEnergies work, stored;
    double damped_normal = 0, damped_tangential = 0;
    double normal_loading_work = 0, tangential_limit_work = 0;
    std::int64_t worst_contact = -1;  // first contact beyond the overlap bound
    double worst_ratio = 0;
    Eigen::Matrix3d virial = Eigen::Matrix3d::Zero();  // only with virial tracking
  };
  std::vector<ChunkSums> chunks_;
  // Each thread's particle chunks in each parallel loop of the step.
  struct LoopShares {
    ChunkShares pack, contacts, gather, drift;
    double idle_seconds() const {
      return pack.idle_seconds() + contacts.idle_seconds() + gather.idle_seconds() +
             drift.idle_seconds();
    }
  } shares_;
};

}  // namespace gransweep
