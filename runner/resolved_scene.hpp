// The runner's job identity: the SHA-256 of a scene's canonical resolved form
// (canonical_scene_json in core's scene_fields.hpp, the one table of scene fields), and
// the preparation scene that shear jobs preparing the same specimen share.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/scene_data.hpp"

namespace gransweep::runner {

// SHA-256 (hex) of canonical_scene_text(scene).
std::string scene_hash(const Scene& scene);

// The preparation scene of a simple_shear scene without specimen.file: the canonical
// scene with everything the specimen preparation does not read normalised, so shear
// scenes that prepare the same specimen share it (dem-sweep's specimen jobs, run with
// dem-run --prepare-only). contact.mu_p/mu_r/mu_tw become the preparation's friction
// (as preparation_contact does), loading keeps only normal_stress_kpa (the rest at
// defaults), numerics.servo_integral is 0 (settling is proportional only) and output is
// left out. Empty (null) for any other scene.
nlohmann::json preparation_scene_json(const Scene& scene);

}  // namespace gransweep::runner
