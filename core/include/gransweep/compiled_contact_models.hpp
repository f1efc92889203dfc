// The compositions of contact models this build compiles kernels for: the list
// GRANSWEEP_CONTACT_MODELS of contract/CMakeLists.txt ("normal/tangential/twisting" entries,
// e.g. "hertz/mindlin/separate"), from which the build generates one file per entry. Each
// composition costs about 45 s of compile time (32 kernels); a scene whose composition is
// not compiled is refused at load with the line to add.
#pragma once

#include <string>
#include <vector>

#include "gransweep/contact_model_table.hpp"
#include "gransweep/contact_params.hpp"
#include "gransweep/system.hpp"

namespace gransweep {

using KernelsOf = System::KernelTable (*)();

struct CompiledComposition {
  std::size_t normal, tangential, twisting;  // indices into the registry's lists
  KernelsOf kernels;
};

// Every compiled composition (the default first).
const std::vector<CompiledComposition>& compiled_compositions();

// The kernels of the scene's composition, or nullptr when the build does not compile it.
KernelsOf compiled_contact_kernels(const ContactParams& contact);

// composition_compiled and uncompiled_contact_models_message (contact_model_table.hpp)
// answer from the same list without the kernel.

}  // namespace gransweep
