// System's choice of contact kernel: the compiled composition of the scene's contact
// models (compiled_contact_models.hpp), and within it the instantiation holding exactly
// the effects the scene uses (system_contacts_impl.hpp).
#include <stdexcept>

#include "gransweep/compiled_contact_models.hpp"
#include "gransweep/system.hpp"

namespace gransweep {

void System::select_kernel() {
  const KernelsOf kernels = compiled_contact_kernels(contact_);
  if (kernels == nullptr) {
    // The scene loader refuses such a scene first (run_plan.cpp), with the pointer.
    throw std::invalid_argument(uncompiled_contact_models_message(contact_));
  }
  const unsigned index = (contact_.rolling_acts() ? 16u : 0u) |
                         (contact_.twisting_acts() ? 8u : 0u) |
                         (contact_.damping_acts() ? 4u : 0u) | (config_.energy_ledger ? 2u : 0u) |
                         (track_virial_ ? 1u : 0u);
  contact_kernel_ = kernels()[index];
}

void System::evaluate_contacts(double spring_dt) {
  (this->*contact_kernel_)(spring_dt);
}

}  // namespace gransweep
