// dem-run --continue DIR --to-strain S | --to-cycles N: a shear run (finished, or
// interrupted) goes on to more strain, or more cycles, in its own run directory. The
// series and final state are bitwise those of one run to S: it replays from the state
// one step before the old end (continue.h5), the last one the longer run shares.
#pragma once

#include <optional>
#include <string>

#include "gransweep/scene.hpp"

namespace gransweep {

struct ContinueTarget {
  std::optional<double> to_strain;  // monotonic runs: the new max_strain
  std::optional<int> to_cycles;     // cyclic runs: the new number of cycles
};

// Makes DIR a run of the extended scene, interrupted where the old one can go on:
// checkpoint.h5 from continue.h5 (a finished run) or as it is (an interrupted one), no
// summary.json, and scene.json with the new max_strain or cycles. Returns that scene, to
// run with run_shear_scene(scene, DIR, /*resume=*/true). Throws InvalidInput naming the
// option and the allowed range (a free scene, a target not beyond the run's, the wrong
// option for the loading mode, nothing to continue from); DIR is left as it was then.
Scene prepare_continuation(const std::string& dir, const ContinueTarget& target);

}  // namespace gransweep
