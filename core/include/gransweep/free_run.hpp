// Runs a "kind": "free" scene: particles with initial velocities in a box, no external
// loading, for a fixed duration. Used for users' own small scenes and analytic tests.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>

#include "gransweep/scene.hpp"
#include "gransweep/stable_dt.hpp"
#include "gransweep/system.hpp"

namespace gransweep {

struct TimeStep {
  double dt;
  StableStep stable;
};

// The run's dt: time.dt if given (refused with InvalidInput if above the stable step),
// else time.dt_safety times the stable step.
TimeStep resolve_time_step(const Scene& scene, const Particles& particles);

// One line for the run's log: dt, the stable step, the spring that sets it, and each
// acting mode's time, e.g. "dt 1.5e-08 s = 0.15 x stable 1e-07 s (set by the rolling
// spring; normal 1.02e-06 s, ...)".
std::string describe_time_step(const TimeStep& ts);

Particles make_particles(const Scene& scene);
System make_system(const Scene& scene, double dt);

// Progress callback: fraction done in [0, 1], steps per second so far.
using ProgressFn = std::function<void(double fraction, double steps_per_second)>;

// Runs the scene to its duration and returns the summary (schemas/summary.schema.json).
nlohmann::json run_free_scene(const Scene& scene, const ProgressFn& progress = {});

}  // namespace gransweep
