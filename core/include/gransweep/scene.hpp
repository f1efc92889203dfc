// Loading a scene for a run: the contract's parsing (scene_data.hpp), then the run plan
// (run_plan.hpp: the time step, the step count and, for a free scene, the energies its
// particles can reach and the initial overlaps), which needs the kernel. A scene that
// cannot run is refused before any work, each line naming a JSON pointer (InvalidInput).
#pragma once

#include <string>

#include "gransweep/scene_data.hpp"

namespace gransweep {

Scene load_scene_text(const std::string& json_text, const std::string& source_dir = "");
Scene load_scene_file(const std::string& path);

}  // namespace gransweep
