// The canonical resolved form of a scene: the job identity of the campaign runner.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/scene.hpp"

namespace gransweep::runner {

// Every Scene field the scene's kind uses, defaults filled in, as a scene document that
// itself passes the scene schema (load_scene_text of its dump resolves to the same
// document). Keys are sorted (nlohmann::json's std::map), numbers keep their C++ type
// (so 0.40, 0.4 and 4e-1 all become the double 0.4, printed in the shortest form that
// reads back exactly). specimen.file, when given, is an absolute, normalised path.
// Fields the kind cannot set are left out (a simple_shear scene has no box, particles or
// time; a free scene has no specimen, loading or shear-only numerics and output); so is
// source_dir, which only matters through specimen.file.
nlohmann::json resolved_scene_json(const Scene& scene);

// resolved_scene_json(scene).dump(): compact, sorted, deterministic.
std::string canonical_scene_text(const Scene& scene);

// SHA-256 (hex) of canonical_scene_text(scene).
std::string scene_hash(const Scene& scene);

// The preparation scene of a simple_shear scene without specimen.file: the resolved
// scene with everything the specimen preparation does not read normalised, so shear
// scenes that prepare the same specimen share it (dem-sweep's specimen jobs, run with
// dem-run --prepare-only). contact.mu_p/mu_r/mu_tw become the preparation's friction
// (as preparation_contact does), loading keeps only normal_stress_kpa (the rest at
// defaults) and output is left out. Empty (null) for any other scene.
nlohmann::json preparation_scene_json(const Scene& scene);

}  // namespace gransweep::runner
