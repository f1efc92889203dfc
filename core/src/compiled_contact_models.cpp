// Looking up the scene's composition among the compiled ones (the list itself is
// generated: src/compiled_contact_models.cpp.in).
#include "gransweep/compiled_contact_models.hpp"

#include "gransweep/contact_models/registry.hpp"

namespace gransweep {

KernelsOf compiled_contact_kernels(const ContactParams& c) {
  for (const CompiledComposition& k : compiled_compositions()) {
    if (k.normal == c.normal_model && k.tangential == c.tangential_model &&
        k.twisting == c.twisting_model)
      return k.kernels;
  }
  return nullptr;
}

std::string uncompiled_contact_models_message(const ContactParams& c) {
  const std::string wanted =
      composition_label(c.normal_model, c.tangential_model, c.twisting_model);
  std::string have;
  for (const CompiledComposition& k : compiled_compositions()) {
    if (!have.empty()) have.push_back(';');
    have.append(composition_label(k.normal, k.tangential, k.twisting));
  }
  return "contact models " + wanted + " (normal/tangential/twisting) are not compiled in this " +
         "build, which has " + have + "; add it: cmake -B build -DGRANSWEEP_CONTACT_MODELS=\"" +
         have + ";" + wanted + "\" and rebuild";
}

}  // namespace gransweep
