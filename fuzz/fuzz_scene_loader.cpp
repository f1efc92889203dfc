// Fuzz target: the scene loader (JSON syntax, schema, defaults, semantic checks). A
// loaded scene must hold what scene.hpp promises the kernel: finite particle values and,
// on a periodic axis, positions wrapped into [0, L).
#include <cmath>
#include <stdexcept>
#include <string>

#include "fuzz_targets.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/scene.hpp"
#include "invalid_input_check.hpp"

namespace gransweep::fuzz {
namespace {

void check_particles(const Scene& scene) {
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    const ParticleInit& p = scene.particles[i];
    bool ok = std::isfinite(p.r) && p.x.allFinite() && p.v.allFinite() && p.w.allFinite();
    for (int k = 0; k < 3; ++k) {
      if (scene.box.periodic[k]) ok = ok && p.x[k] >= 0 && p.x[k] < scene.box.size[k];
    }
    if (!ok) {
      throw std::logic_error("loaded scene: particle " + std::to_string(i) +
                             " is not finite or not wrapped into the periodic box");
    }
  }
}

}  // namespace

int scene_loader(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // The loader only joins a relative specimen.file onto source_dir; it reads nothing.
    check_particles(load_scene_text(text, "/nonexistent/fuzz-scene-dir"));
  } catch (const InvalidInput& e) {
    check_invalid_input(e);
  }
  return 0;
}

}  // namespace gransweep::fuzz

GRANSWEEP_FUZZ_ENTRY(scene_loader)
