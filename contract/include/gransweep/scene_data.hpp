// A scene: everything one dem-run needs, parsed and validated from JSON
// (schemas/scene.schema.json). Defaults are applied by the parser, so a Scene is always
// complete. This is the contract's part, which needs no kernel: dem-sweep parses, checks
// and identifies scenes with it; dem-run loads them through gransweep/scene.hpp, which
// adds the run-plan checks that need the kernel.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

// The kinds of scene and of shear loading, each named once as the scene JSON spells it
// (the schema's enums).
enum class SceneKind { kFree, kSimpleShear };
enum class LoadingMode { kMonotonic, kCyclic };

constexpr std::string_view to_string(SceneKind k) {
  return k == SceneKind::kSimpleShear ? "simple_shear" : "free";
}
constexpr std::string_view to_string(LoadingMode m) {
  return m == LoadingMode::kCyclic ? "cyclic" : "monotonic";
}
// From the scene's spelling; throws std::invalid_argument for any other (the schema's
// enum admits none, so that is a bug).
inline SceneKind scene_kind_named(std::string_view name) {
  if (name == to_string(SceneKind::kFree)) return SceneKind::kFree;
  if (name == to_string(SceneKind::kSimpleShear)) return SceneKind::kSimpleShear;
  throw std::invalid_argument("no scene kind \"" + std::string(name) + "\"");
}
inline LoadingMode loading_mode_named(std::string_view name) {
  if (name == to_string(LoadingMode::kMonotonic)) return LoadingMode::kMonotonic;
  if (name == to_string(LoadingMode::kCyclic)) return LoadingMode::kCyclic;
  throw std::invalid_argument("no loading mode \"" + std::string(name) + "\"");
}

struct ParticleInit {
  Vec3 x = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
  double r = 0;
};

struct Numerics {
  double skin = 0.4;         // Verlet skin, in units of the smallest particle radius
  double max_overlap = 0.5;  // overlap / smaller radius beyond which a run fails (exit 3)
  // Multiplies every particle's moment of inertia (a quasi-static speed-up: the rolling
  // and twisting springs then no longer limit dt). 1 = physical spheres.
  double rotational_inertia_scale = 1.0;
  // Top-platen servo gain: the fraction of the normal-stress error the platen's motion
  // would correct on its own contacts per mean contact time sqrt(m_mean / K_n). Tied to
  // the contact time rather than the step: a per-step gain that suits dt = 1e-7 s makes
  // the platen chatter at 1e-8 s.
  double servo_gain = 1.5;
  // Integral action of the servo: the fraction of the accumulated stress error (summed
  // per mean contact time) corrected per contact time. 0 = proportional only, which
  // leaves a mean error wherever the layer dilates steadily or its platen contacts
  // fluctuate with the stress, as at high inertial number.
  double servo_integral = 0.0;
};

struct TimeControl {
  double duration = 0;       // simulated time (s)
  std::optional<double> dt;  // explicit step (s); must not exceed the stable step
  double dt_safety = 0.15;   // dt = dt_safety * stable dt, when dt is not given
};

struct OutputControl {
  bool final_state = false;  // write final_particles[] into summary.json
  // simple_shear only:
  double every_strain = 0.005;              // series sampling interval in shear strain
  std::vector<double> snapshots_at_strain;  // accumulated |strain| travelled at each snapshot
  // Checkpoint cadence (HDF5, for dem-run --resume); whichever comes first, 0 = never.
  std::uint64_t checkpoint_every_steps = 0;
  double checkpoint_every_minutes = 10.0;
};

// One size class of the specimen.
struct SizeFraction {
  double radius_um = 100;
  int count = 0;
};

// How the specimen is prepared: random loose packing, then consolidation to the target
// normal stress with its own friction (so a sweep over the shear phase's mu_p shears one
// and the same specimen) and local damping (preparation only).
struct Preparation {
  double mu_p = 0.1;
  double mu_r = 0.1;
  double local_damping = 0.7;          // Cundall non-viscous damping coefficient (0..1)
  double initial_fraction = 0.3;       // solid fraction of the random loose packing
  double max_compression_rate = 1000;  // 1/s, affine compression speed while loose
  // Equilibrium criteria: all must hold for the specimen to count as consolidated.
  double stress_tolerance = 0.01;        // |sigma_yy - target| / target
  double unbalanced_force_ratio = 1e-3;  // mean |net force| / mean contact force
  double kinetic_ratio = 1e-5;           // kinetic / stored energy
  std::uint64_t max_steps = 2000000;     // give up (exit 1) beyond this
};

struct SpecimenSpec {
  Vec3 box_mm{10.0, 10.0, 3.5};  // x (shear), y (height), z (depth) before scaling
  std::vector<SizeFraction> fractions{{200, 2500}, {150, 5000}, {100, 10000}};
  double scale = 1.0;  // multiplies every count and the box volume
  std::uint64_t seed = 1;
  Preparation preparation;
  std::string file;  // a consolidated specimen (HDF5) to shear instead of preparing one
};

struct Loading {
  double normal_stress_kpa = 700;
  LoadingMode mode = LoadingMode::kMonotonic;
  double shear_velocity = 0.1;    // m/s, top platen in +x
  double max_strain = 0.25;       // monotonic
  double strain_amplitude = 0.2;  // cyclic: triangular between +-amplitude
  int cycles = 1;                 // cyclic
  // Steady-state statistics window in strain (monotonic); cyclic runs use every cycle
  // after the first.
  double steady_from = 0.1;
};

struct Scene {
  SceneKind kind = SceneKind::kFree;
  std::string source_dir;  // directory of the scene file, for relative paths
  Box box;
  double density = 2650.0;      // kg/m^3
  Vec3 gravity = Vec3::Zero();  // m/s^2, free scenes; zero = no gravity (costs nothing)
  ContactParams contact;
  std::vector<ParticleInit> particles;  // free scenes
  SpecimenSpec specimen;                // simple_shear scenes
  Loading loading;                      // simple_shear scenes
  Numerics numerics;
  TimeControl time;
  OutputControl output;
};

// Parses, validates (JSON Schema + the checks of several values together, the contact
// models' keys, a composition this build compiles) and applies defaults; everything but
// the run plan (run_plan.hpp). Throws InvalidInput whose lines each name a JSON pointer
// and what was expected. source_dir becomes Scene::source_dir, against which a relative
// specimen.file resolves; parse_scene_file passes the file's directory (absolute).
Scene parse_scene_text(const std::string& json_text, const std::string& source_dir = "");
Scene parse_scene_file(const std::string& path);

}  // namespace gransweep
