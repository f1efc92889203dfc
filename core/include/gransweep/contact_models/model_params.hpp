// The keys of a scene's "contact" object that a sub-model reads, declared by each model
// (`static constexpr std::array params{...}`). From these declarations alone the loader
// refuses a key that the scene's models do not read, requires the keys that a chosen
// model has no default for, and the job identity holds a key only where the scene's
// models read it (docs/physics.md, section 1). Keys no model declares (damping) are read
// by the law itself, whatever the models.
#pragma once

#include <string_view>

namespace gransweep {

struct ModelParam {
  std::string_view key;            // under /contact
  std::string_view required = {};  // empty: it has a default; else what the scene must give
};

}  // namespace gransweep
