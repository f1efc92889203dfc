// Runs a "kind": "free" scene: particles with initial velocities in a box, no external
// loading, for a fixed duration. Used for users' own small scenes and analytic tests.
#pragma once

#include <nlohmann/json.hpp>

#include "gransweep/progress.hpp"
#include "gransweep/run_plan.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/system.hpp"

namespace gransweep {

Particles make_particles(const Scene& scene);
System make_system(const Scene& scene, double dt);

// Runs the scene to its duration and returns the summary (schemas/summary.schema.json).
nlohmann::json run_free_scene(const Scene& scene, const ProgressFn& progress = {});

}  // namespace gransweep
