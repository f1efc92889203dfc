// What a scene's contact models imply for the rest of the kernel, dispatched once per
// run (not per contact) through the registry.
#include <algorithm>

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

namespace gransweep {
namespace {

// Calls f(axis, index, params, name) for every model of every axis, in registry order.
template <class List, class F>
void for_each_model_of(std::string_view axis, F& f) {
  for (std::size_t i = 0; i < List::size; ++i)
    List::visit(i, [&](auto model) {
      using M = typename decltype(model)::type;
      f(axis, i, M::params, M::name);
    });
}
template <class F>
void for_each_model(F f) {
  for_each_model_of<NormalModels>("normal", f);
  for_each_model_of<TangentialModels>("tangential", f);
  for_each_model_of<TwistingModels>("twisting", f);
}

bool chosen(const ContactParams& c, std::string_view axis, std::size_t index) {
  if (axis == "normal") return c.normal_model == index;
  if (axis == "tangential") return c.tangential_model == index;
  return c.twisting_model == index;
}

std::string reader(std::string_view axis, std::string_view name) {
  return std::string(axis) + " \"" + std::string(name) + "\"";
}

void append(std::string& list, const std::string& item) {
  if (!list.empty()) list += ", ";
  list += item;
}

}  // namespace

std::vector<std::string> declared_contact_keys() {
  std::vector<std::string> keys;
  for_each_model([&](std::string_view, std::size_t, const auto& params, std::string_view) {
    for (const ModelParam& p : params)
      if (std::find(keys.begin(), keys.end(), p.key) == keys.end()) keys.emplace_back(p.key);
  });
  return keys;
}

bool contact_models_read(const ContactParams& c, std::string_view key) {
  bool declared = false, read = false;
  for_each_model([&](std::string_view axis, std::size_t i, const auto& params, std::string_view) {
    for (const ModelParam& p : params) {
      if (p.key != key) continue;
      declared = true;
      read = read || chosen(c, axis, i);
    }
  });
  return read || !declared;
}

std::string contact_key_readers(std::string_view key) {
  std::string readers;
  for_each_model(
      [&](std::string_view axis, std::size_t, const auto& params, std::string_view name) {
        for (const ModelParam& p : params)
          if (p.key == key) append(readers, reader(axis, name));
      });
  return readers;
}

std::vector<RequiredContactKey> required_contact_keys(const ContactParams& c) {
  std::vector<RequiredContactKey> required;
  for_each_model(
      [&](std::string_view axis, std::size_t i, const auto& params, std::string_view name) {
        if (!chosen(c, axis, i)) return;
        for (const ModelParam& p : params) {
          if (p.required.empty()) continue;
          auto it = std::find_if(required.begin(), required.end(),
                                 [&](const RequiredContactKey& r) { return r.key == p.key; });
          if (it == required.end())
            it = required.insert(required.end(), {std::string(p.key), std::string(p.required), {}});
          append(it->required_by, reader(axis, name));
        }
      });
  return required;
}

}  // namespace gransweep
