#include "gransweep/progress_file.hpp"

#include <exception>
#include <utility>

#include "gransweep/atomic_file.hpp"

namespace gransweep {

nlohmann::json progress_json(const Progress& p, double phase_steps, double phase_seconds) {
  const double rate = phase_seconds > 0 ? phase_steps / phase_seconds : 0.0;
  nlohmann::json eta = nullptr;
  if (p.fraction >= 1.0) {
    eta = 0.0;
  } else if (p.total_steps > 0 && rate > 0) {
    eta = (p.total_steps - p.steps) / rate;
  }
  return {{"phase", std::string(p.phase)}, {"fraction", p.fraction},   {"steps", p.steps},
          {"total_steps", p.total_steps},  {"steps_per_second", rate}, {"eta_seconds", eta}};
}

std::optional<double> progress_seconds_left(const nlohmann::json& progress) {
  if (!progress.is_object() || progress.value("total_steps", 0.0) <= 0 ||
      !progress.contains("eta_seconds") || !progress["eta_seconds"].is_number())
    return std::nullopt;
  return progress["eta_seconds"].get<double>();
}

ProgressFile::ProgressFile(std::string path, double interval_s, Clock now)
    : path_(std::move(path)), interval_(interval_s), now_(std::move(now)) {}

void ProgressFile::report(const Progress& p) {
  const double now = now_();
  if (p.phase != phase_) {
    phase_ = std::string(p.phase);
    start_time_ = now;
    start_steps_ = p.steps;
  }
  if (p.fraction < 1.0 && now - last_write_ < interval_) return;
  last_write_ = now;
  // Progress is advisory: a file that cannot be written (a full disk) must not end the
  // run; the run's own outputs report such trouble.
  try {
    write_file_atomically(path_,
                          progress_json(p, p.steps - start_steps_, now - start_time_).dump());
  } catch (const std::exception&) {
  }
}

}  // namespace gransweep
