#include "gransweep/summary.hpp"

#include <unistd.h>

#include <cmath>

#include "gransweep/errors.hpp"

namespace gransweep {
namespace {

nlohmann::json modes_json(const ModeEnergies& e) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t k = 0; k < kModeCount; ++k) out[std::string(kEnergyModes[k].name)] = e[k];
  return out;
}

nlohmann::json vec_json(const Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

}  // namespace

nlohmann::json energy_json(const EnergyLedger& l) {
  return {{"work_in", l.work_in},
          {"work_gravity", l.work_gravity},
          {"kinetic_initial", l.kinetic_initial},
          {"kinetic", l.kinetic()},
          {"kinetic_translational", l.kinetic_translational},
          {"kinetic_rotational", l.kinetic_rotational},
          {"stored_initial", l.stored_initial.total()},
          {"stored", modes_json(l.stored)},
          {"contact_work", modes_json(l.contact_work)},
          {"dissipated", modes_json(l.dissipated())},
          {"damped", {{"normal", l.damped_normal}, {"tangential", l.damped_tangential}}},
          {"normal_loading_work", l.normal_loading_work},
          {"tangential_limit_work", l.tangential_limit_work},
          {"residual", l.residual()},
          {"balance_error", l.balance_error()}};
}

nlohmann::json time_step_json(double dt, const StableStep& stable) {
  nlohmann::json modes = nlohmann::json::object();
  for (const auto& m : stable.modes) modes[std::string(to_string(m.mode))] = m.seconds;
  return {{"dt", dt},
          {"stable_dt", stable.dt},
          {"limiting_mode", std::string(to_string(stable.limiting_mode))},
          {"mode_times", modes}};
}

nlohmann::json particle_state_json(const Particles& p) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.push_back({{"x", vec_json(p.x[i])}, {"v", vec_json(p.v[i])}, {"w", vec_json(p.w[i])}});
  }
  return out;
}

nlohmann::json provenance_json() {
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  return {{"code_version", code_version()}, {"compiler", compiler_name()}, {"host", host}};
}

namespace {

// The pointer of the first number in j that is not finite, or empty.
std::string first_non_finite(const nlohmann::json& j, const std::string& at) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return at.empty() ? "/" : at;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (auto p = first_non_finite(it.value(), at + "/" + it.key()); !p.empty()) return p;
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (auto p = first_non_finite(j[i], at + "/" + std::to_string(i)); !p.empty()) return p;
    }
  }
  return {};
}

}  // namespace

void write_summary(const std::string& path, const nlohmann::json& summary) {
  if (const std::string at = first_non_finite(summary, ""); !at.empty()) {
    throw NumericalFailure(
        "the run ended with a non-finite " + at.substr(1) + " (" +
        format_number(summary.at(nlohmann::json::json_pointer(at)).get<double>()) +
        "); no summary.json was written");
  }
  write_file_atomically(path, summary.dump(2) + "\n");
}

}  // namespace gransweep
