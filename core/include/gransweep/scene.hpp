// A scene: everything one dem-run needs, parsed and validated from JSON
// (schemas/scene.schema.json). Defaults are applied by the loader, so a Scene is
// always complete.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

struct ParticleInit {
  Vec3 x = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
  double r = 0;
};

struct Numerics {
  double skin = 0.4;         // Verlet skin, in units of the smallest particle radius
  double max_overlap = 0.5;  // overlap / smaller radius beyond which a run fails (exit 3)
};

struct TimeControl {
  double duration = 0;       // simulated time (s)
  std::optional<double> dt;  // explicit step (s); must not exceed the stable step
  double dt_safety = 0.15;   // dt = dt_safety * stable dt, when dt is not given
};

struct OutputControl {
  bool final_state = false;  // write final_particles[] into summary.json
};

struct Scene {
  std::string kind = "free";
  Box box;
  double density = 2650.0;  // kg/m^3
  ContactParams contact;
  std::vector<ParticleInit> particles;
  Numerics numerics;
  TimeControl time;
  OutputControl output;
};

// Parses, validates (JSON Schema + semantic checks) and applies defaults.
// Throws InvalidInput whose lines each name a JSON pointer and what was expected.
Scene load_scene_text(const std::string& json_text);
Scene load_scene_file(const std::string& path);

}  // namespace gransweep
