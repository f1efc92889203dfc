// The kernels of each compiled composition, in the order of the contract's list
// (compiled_compositions_list.hpp, generated from GRANSWEEP_CONTACT_MODELS); the
// contact_kernels_N.cpp files instantiate them.
#include "gransweep/compiled_contact_models.hpp"

#include <utility>

#include "gransweep/compiled_compositions_list.hpp"
#include "gransweep/contact_models/registry.hpp"

namespace gransweep {
namespace {

template <std::size_t... I>
std::vector<CompiledComposition> compositions(std::index_sequence<I...>) {
  constexpr auto& list = kCompiledCompositions;
  return {CompiledComposition{
      list[I].normal, list[I].tangential, list[I].twisting,
      &System::kernels_of<CompositionAt<list[I].normal, list[I].tangential, list[I].twisting>>}...};
}

}  // namespace

const std::vector<CompiledComposition>& compiled_compositions() {
  static const std::vector<CompiledComposition> list =
      compositions(std::make_index_sequence<kCompiledCompositions.size()>());
  return list;
}

KernelsOf compiled_contact_kernels(const ContactParams& c) {
  for (const CompiledComposition& k : compiled_compositions()) {
    if (k.normal == c.normal_model && k.tangential == c.tangential_model &&
        k.twisting == c.twisting_model)
      return k.kernels;
  }
  return nullptr;
}

}  // namespace gransweep
