#include "gransweep/summary.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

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
  for (const auto& m : stable.modes) modes[m.mode] = m.seconds;
  return {{"dt", dt},
          {"stable_dt", stable.dt},
          {"limiting_mode", stable.limiting_mode},
          {"mode_times", modes}};
}

nlohmann::json particle_state_json(const Particles& p) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.push_back({{"x", vec_json(p.x[i])}, {"v", vec_json(p.v[i])}, {"w", vec_json(p.w[i])}});
  }
  return out;
}

std::string version_line(const std::string& program) {
  return program + " " + GRANSWEEP_VERSION + " (" + GRANSWEEP_COMPILER + ")";
}

nlohmann::json provenance_json() {
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  return {{"code_version", GRANSWEEP_VERSION}, {"compiler", GRANSWEEP_COMPILER}, {"host", host}};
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

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot flush " + tmp + ": " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(err));
  }
}

}  // namespace gransweep
