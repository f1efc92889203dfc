// The one table of scene fields: every key a scene document may set, with the Scene
// member it fills and the kinds that may set it. The loader reads through it and the
// canonical resolved scene (the campaign runner's job identity) is written from it, so
// a key cannot be read without also entering the identity. Defaults are Scene's own
// member initialisers (scene.hpp), plus the few that follow another field (ktw = kr,
// mu_tw = mu_r), which the table states.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/scene_data.hpp"

namespace gransweep {

enum SceneKinds : unsigned { kFreeScene = 1, kShearScene = 2, kBothKinds = 3 };

// The kind bit of a Scene::kind string ("free" or "simple_shear").
SceneKinds kind_bit(SceneKind kind);

struct SceneField {
  std::string pointer;  // JSON pointer into the scene document, e.g. "/contact/kn"
  SceneKinds kinds;     // the kinds whose documents may set it
  // Sets the member from the document's value (schema-valid, so the type is right).
  std::function<void(const nlohmann::json&, Scene&)> read;
  // The member as JSON, for the canonical scene.
  std::function<nlohmann::json(const Scene&)> write;
  // Whether the canonical scene holds the field (an explicit dt excludes dt_safety; an
  // empty specimen.file means none).
  std::function<bool(const Scene&)> present;
  // Applied when the document does not set the field and its default follows another
  // field's value; empty when Scene's member initialiser is the default.
  std::function<void(Scene&)> derived_default;
};

const std::vector<SceneField>& scene_fields();

// The pointer of the field of `kind` whose last key is `key` ("dt" gives /time/dt in a
// free scene, /numerics/dt in a simple_shear one), for error messages.
std::string pointer_for(SceneKind kind, const std::string& key);

// Fills `scene` from a schema-valid document through the table. scene.kind and
// scene.source_dir must be set first (a relative specimen.file is joined to source_dir
// when that is not empty).
void read_scene_fields(const nlohmann::json& doc, Scene& scene);

// Every field of the scene's kind with its resolved value (defaults filled in), as a
// scene document that passes the schema and loads back to the same document. Keys are
// sorted; numbers keep their C++ type (0.40, 0.4 and 4e-1 are one double, printed in the
// shortest form that reads back exactly).
nlohmann::json canonical_scene_json(const Scene& scene);

// canonical_scene_json(scene).dump(): compact, sorted, deterministic.
std::string canonical_scene_text(const Scene& scene);

}  // namespace gransweep
