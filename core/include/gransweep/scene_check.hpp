// dem-run --check-scenes: every scene of a framed request (scene_check_frames.hpp) loaded
// as a run loads it (load_scene_text: the contract's checks, then the run plan), one
// answer each, so dem-sweep submit refuses at once what a worker would refuse later.
#pragma once

#include <istream>
#include <ostream>

namespace gransweep {

// Answers each scene of `in` on `out`. Throws InvalidInput on a malformed request.
void check_scenes(std::istream& in, std::ostream& out);

}  // namespace gransweep
