// The contact sub-models as types, one registration line each (docs/physics.md, section
// 1). A scene names one model per axis ("contact": {"normal", "tangential", "twisting"});
// the names, their order (the first of each list is the default) and the keys each model
// reads are the contract's (contact_model_table.hpp), and each list here is checked to
// follow it. ContactParams holds the index into each list, and the kernel is compiled for
// the compositions GRANSWEEP_CONTACT_MODELS names (compiled_contact_models.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "gransweep/contact_model_table.hpp"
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

// Each type list holds the contract's models in the contract's order.
template <class List>
constexpr bool follows_table(const AxisModels& table) {
  if (List::size != table.size()) return false;
  for (std::size_t i = 0; i < List::size; ++i)
    if (List::names[i] != table.models[i].name) return false;
  return true;
}
static_assert(follows_table<NormalModels>(kNormalModelTable));
static_assert(follows_table<TangentialModels>(kTangentialModelTable));
static_assert(follows_table<TwistingModels>(kTwistingModelTable));

}  // namespace gransweep
