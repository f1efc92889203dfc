// The contact modes of the energy ledger, written once (docs/physics.md, section 2).
// Everything that holds one number per mode is generated from this list: the per-mode
// energies of a contact and of the ledger (ModesOf), the energy blocks of summary.json,
// the series.h5 stored_* and dissipated_* columns, the ledger's attributes in checkpoints.
// summary.schema.json's "modes" must list the same names (tests/test_energy_modes.cpp).
// A sub-model books into a mode by its name: out.work.rolling.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

// X(name, what its spring is, what its dissipation is): the series descriptions.
#define GRANSWEEP_ENERGY_MODES(X)                     \
  X(normal, "normal spring", "the normal hysteresis") \
  X(tangential, "tangential spring", "sliding")       \
  X(rolling, "rolling spring", "rolling")             \
  X(twisting, "twisting spring", "twisting")

namespace gransweep {

struct EnergyMode {
  std::string_view name;
  std::string_view spring;       // "stored <spring> energy"
  std::string_view dissipation;  // "dissipated by <dissipation>"
};

#define GRANSWEEP_MODE_INFO(name, spring, dissipation) EnergyMode{#name, spring, dissipation},
inline constexpr std::array kEnergyModes = {GRANSWEEP_ENERGY_MODES(GRANSWEEP_MODE_INFO)};
#undef GRANSWEEP_MODE_INFO
inline constexpr std::size_t kModeCount = kEnergyModes.size();

// One T per mode: energies of a contact (T = double or SIMD lanes) or of the system.
template <class T>
struct ModesOf {
#define GRANSWEEP_MODE_MEMBER(name, spring, dissipation) T name = T(0.0);
  GRANSWEEP_ENERGY_MODES(GRANSWEEP_MODE_MEMBER)
#undef GRANSWEEP_MODE_MEMBER

  // The modes in kEnergyModes order.
  static constexpr std::array<T ModesOf::*, kModeCount> members() {
#define GRANSWEEP_MODE_POINTER(name, spring, dissipation) &ModesOf::name,
    return {GRANSWEEP_ENERGY_MODES(GRANSWEEP_MODE_POINTER)};
#undef GRANSWEEP_MODE_POINTER
  }
  T& operator[](std::size_t k) {
    return this->*members()[k];
  }
  const T& operator[](std::size_t k) const {
    return this->*members()[k];
  }

  T total() const {
    T sum(0.0);
    for (std::size_t k = 0; k < kModeCount; ++k) sum += (*this)[k];
    return sum;
  }
  ModesOf& operator+=(const ModesOf& o) {
    for (std::size_t k = 0; k < kModeCount; ++k) (*this)[k] += o[k];
    return *this;
  }
  ModesOf operator-(const ModesOf& o) const {
    ModesOf out;
    for (std::size_t k = 0; k < kModeCount; ++k) out[k] = (*this)[k] - o[k];
    return out;
  }
};

// The mode names, space-separated, in table order: the "mode_order" of a checkpoint's
// ledger and the "energy_modes" of series.h5, from which scripts read the modes.
inline std::string energy_mode_names() {
  std::string names;
  for (const EnergyMode& mode : kEnergyModes) {
    if (!names.empty()) names.push_back(' ');
    names.append(mode.name);
  }
  return names;
}

// Per-mode energy numbers of the system: work, stored and dissipated energies (J).
using ModeEnergies = ModesOf<double>;

}  // namespace gransweep
