// What a scene's contact models imply for the rest of the kernel, dispatched once per
// run (not per contact) through the registry.
#include "gransweep/contact_models/registry.hpp"

namespace gransweep {

bool ContactParams::tangential_acts() const {
  // A linear spring needs K_s; Mindlin's stiffness follows from E and nu.
  return mu_p > 0 && (tangential_model != TangentialModels::index_of("linear") || ks > 0);
}

bool ContactParams::rolling_acts() const {
  bool acts = false;
  TwistingModels::visit(twisting_model,
                        [&](auto model) { acts = decltype(model)::type::rolling_acts(*this); });
  return acts;
}

bool ContactParams::twisting_acts() const {
  bool acts = false;
  TwistingModels::visit(twisting_model,
                        [&](auto model) { acts = decltype(model)::type::twisting_acts(*this); });
  return acts;
}

}  // namespace gransweep
