// The run plan of a spec's scenes (the time step against the stable step, the step counts,
// a free scene's energies and overlaps) needs the kernel, which dem-sweep does not link:
// dem-sweep submit asks dem-run --check-scenes (gransweep/scene_check_frames.hpp), once
// for all the distinct scenes, before it opens the database.
#pragma once

#include <string>
#include <vector>

namespace gransweep::runner {

// The error lines of each scene text, in order ([] when it can run), as dem-run loads
// them. Throws std::runtime_error, naming dem_run, when it cannot start or does not answer
// every scene (a crash, an exit status other than 0, a malformed answer).
std::vector<std::vector<std::string>> check_run_plans(const std::string& dem_run,
                                                      const std::vector<std::string>& scene_texts);

}  // namespace gransweep::runner
