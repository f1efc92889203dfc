// The timed part of the whole-run benchmark: the consolidated specimen sheared for a
// fixed number of steps exactly as a simple-shear run drives it (top platen at the shear
// velocity, its height servo-controlled to the normal stress, bottom platen fixed).
#pragma once

#include <cstdint>

#include "gransweep/scene.hpp"
#include "gransweep/system.hpp"
#include "gransweep/system_state.hpp"

namespace gransweep::bench {

struct ShearBenchOptions {
  std::uint64_t warmup_steps = 100;  // run before the clock starts
  std::uint64_t steps = 1000;        // timed
  bool phase_timing = false;         // per-phase clocks (costs a little)
  bool stress_every_step = false;    // per-particle stress at every step, not on demand
  bool energy_ledger = true;         // per-contact work and stored energy
  Vec3 gravity = Vec3::Zero();       // m/s^2 on the free particles
};

struct ShearBenchResult {
  std::uint64_t particles = 0, steps = 0;
  double seconds = 0;      // wall
  double cpu_seconds = 0;  // process CPU time: less sensitive to a busy machine
  double particle_steps_per_second = 0;
  double particle_steps_per_cpu_second = 0;
  double touching_contacts = 0;       // at the end
  double listed_pairs = 0;            // pairs in the neighbour list at the end
  std::uint64_t neighbor_builds = 0;  // during the timed steps
  double dt = 0;
  double energy_balance_error = 0;
  StepPhaseTimes phases;
};

// The System takes the specimen over (no copy of it stays behind).
ShearBenchResult shear_steps(const Scene& scene, SystemState specimen, const SystemConfig& config,
                             const ShearBenchOptions& options);

// The shear run's SystemConfig for this scene (dt as a run resolves it, skin, bound).
SystemConfig shear_config(const Scene& scene, const SystemState& specimen);

}  // namespace gransweep::bench
