// What a scene's contact models imply for the rest of the kernel, dispatched once per
// run (not per contact) through the registry.
#include "gransweep/contact_models/registry.hpp"

namespace gransweep {

bool ContactParams::tangential_acts() const {
  bool acts = false;
  TangentialModels::visit(tangential_model,
                          [&](auto model) { acts = decltype(model)::type::acts(*this); });
  return acts;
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
