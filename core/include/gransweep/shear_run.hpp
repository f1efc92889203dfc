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
//   continue.h5     the state one step before the end, kept (dem-run --continue)
//   summary.json    written last, atomically
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/free_run.hpp"
#include "gransweep/progress.hpp"
#include "gransweep/scene.hpp"

namespace gransweep {

// The shear phase's time step (as run_shear_scene resolves it; InvalidInput if refused).
TimeStep shear_time_step(const Scene& scene);

// Runs the scene into out_dir, or continues it from out_dir/checkpoint.h5 when resume is
// set and a checkpoint exists. Reports the preparation's phases (specimen.hpp), then
// "shear" or "cyclic". Returns the summary (also written to summary.json).
nlohmann::json run_shear_scene(const Scene& scene, const std::string& out_dir, bool resume,
                               const ProgressFn& progress = {});

// Prepares the scene's specimen only: writes out_dir/specimen.h5 and a summary.json of
// kind "specimen". Shear jobs that share a preparation use this file (specimen.file).
nlohmann::json prepare_specimen_only(const Scene& scene, const std::string& out_dir,
                                     const ProgressFn& progress = {});

}  // namespace gransweep
