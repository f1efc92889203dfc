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

}  // namespace gransweep::runner
