// The contact sub-models, one registration line each (docs/physics.md, section 1). A
// scene names one model per axis ("contact": {"normal", "tangential", "twisting"}); the
// first of each list is the default. ContactParams holds the index into each list, the
// scene schema's enums must list these names (tests/test_contact_models.cpp checks it),
// and the kernel is compiled for the compositions GRANSWEEP_CONTACT_MODELS names
// (core/CMakeLists.txt; compiled_contact_models.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "gransweep/contact_models/moment_coupled.hpp"
#include "gransweep/contact_models/moment_separate.hpp"
#include "gransweep/contact_models/normal_hertz.hpp"
#include "gransweep/contact_models/normal_walton_braun.hpp"
#include "gransweep/contact_models/tangential_linear.hpp"
#include "gransweep/contact_models/tangential_mindlin.hpp"

namespace gransweep {

template <class... Models>
struct ModelList {
  static constexpr std::size_t size = sizeof...(Models);
  static constexpr std::array<std::string_view, size> names{Models::name...};

  // The index of `name`, or size when no model has it.
  static constexpr std::size_t index_of(std::string_view name) {
    for (std::size_t i = 0; i < size; ++i)
      if (names[i] == name) return i;
    return size;
  }
  template <std::size_t I>
  using at = std::tuple_element_t<I, std::tuple<Models...>>;

  // Calls f(std::type_identity<Model>{}) for the model at `index` (< size).
  template <class F>
  static void visit(std::size_t index, F&& f) {
    std::size_t i = 0;
    (void)((i++ == index ? (f(std::type_identity<Models>{}), true) : false) || ...);
  }
};

using NormalModels = ModelList<NormalWaltonBraun,  // default
                               NormalHertz>;
using TangentialModels = ModelList<TangentialLinear,  // default
                                   TangentialMindlin>;
using TwistingModels = ModelList<MomentSeparate,  // default
                                 MomentCoupled>;

// One model per axis, composed at compile time.
template <class N, class Tg, class Tw>
struct Composition {
  using Normal = N;
  using Tangential = Tg;
  using Twisting = Tw;
};
using DefaultModel = Composition<NormalWaltonBraun, TangentialLinear, MomentSeparate>;

// The composition of the models at these indices.
template <std::size_t N, std::size_t Tg, std::size_t Tw>
using CompositionAt =
    Composition<NormalModels::at<N>, TangentialModels::at<Tg>, TwistingModels::at<Tw>>;

// "normal/tangential/twisting", the spelling of GRANSWEEP_CONTACT_MODELS.
inline std::string composition_label(std::size_t normal, std::size_t tangential,
                                     std::size_t twisting) {
  return std::string(NormalModels::names[normal]) + "/" +
         std::string(TangentialModels::names[tangential]) + "/" +
         std::string(TwistingModels::names[twisting]);
}

}  // namespace gransweep

namespace gransweep {

// What the models read of a scene's "contact" object, from their `params` declarations
// (model_params.hpp); implemented in contact_models.cpp over the three lists above.

// Every key some model declares, once each, in registry order.
std::vector<std::string> declared_contact_keys();

// Whether the scene's models (c's indices) read `key`; true for a key no model declares.
bool contact_models_read(const ContactParams& c, std::string_view key);

// The models that declare `key`, e.g. `normal "hertz", tangential "mindlin"`.
std::string contact_key_readers(std::string_view key);

// The keys the scene's models require (no default), once each, in registry order, with
// what the scene must give and which of its models require it.
struct RequiredContactKey {
  std::string key, what, required_by;
};
std::vector<RequiredContactKey> required_contact_keys(const ContactParams& c);

}  // namespace gransweep
