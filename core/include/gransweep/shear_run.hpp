// Runs a "kind": "simple_shear" scene (docs/physics.md, sections 6-7): prepares (or loads) the
// consolidated specimen, then drives the top platen in x at the shear velocity, its
// height servo-controlled to hold sigma_n, bottom platen fixed; x and z periodic.
// Monotonic to max_strain, or a triangular strain history between +-strain_amplitude.
//
// Run directory:
//   scene.json      the scene as run (what --resume reads)
//   specimen.h5     the consolidated specimen (reusable through specimen.file)
//   series.h5       the time series, one dataset per quantity (docs in the file)
//   snapshot_K.h5/.xmf, snapshots.xmf   particle snapshots for ParaView
//   checkpoint.h5   the latest checkpoint (removed when the run completes)
//   summary.json    written last, atomically
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/free_run.hpp"
#include "gransweep/scene.hpp"

namespace gransweep {

// phase ("prepare", "shear"), fraction done in [0, 1], steps per second.
using RunProgress =
    std::function<void(const std::string& phase, double fraction, double steps_per_second)>;

// The shear phase's time step (as run_shear_scene resolves it; InvalidInput if refused).
TimeStep shear_time_step(const Scene& scene);

// Runs the scene into out_dir, or continues it from out_dir/checkpoint.h5 when resume is
// set and a checkpoint exists. Returns the summary (also written to summary.json).
nlohmann::json run_shear_scene(const Scene& scene, const std::string& out_dir, bool resume,
                               const RunProgress& progress = {});

// Prepares the scene's specimen only: writes out_dir/specimen.h5 and a summary.json of
// kind "specimen". Shear jobs that share a preparation use this file (specimen.file).
nlohmann::json prepare_specimen_only(const Scene& scene, const std::string& out_dir,
                                     const RunProgress& progress = {});

}  // namespace gransweep
