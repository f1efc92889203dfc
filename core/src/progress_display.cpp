#include "gransweep/progress_display.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace gransweep {
namespace {

std::string printf_string(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

}  // namespace

ProgressDisplay::Clock ProgressDisplay::steady_clock() {
  return [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
}

ProgressDisplay::ProgressDisplay(std::FILE* out, bool terminal, double interval_s, Clock now)
    : out_(out), terminal_(terminal), interval_(interval_s), now_(std::move(now)) {}

void ProgressDisplay::report(const Progress& p) {
  const double now = now_();
  if (p.phase != phase_) {  // a new phase starts again from 0 %
    end_line();
    phase_ = std::string(p.phase);
    shown_ = 0;
    start_time_ = now;
    start_steps_ = p.steps;
    // On a terminal the phase shows at once; a log waits one interval, so short phases
    // leave only their closing line.
    last_print_ = terminal_ ? -std::numeric_limits<double>::infinity() : now;
  }
  shown_ = std::max(shown_, std::clamp(p.fraction, 0.0, 1.0));
  const bool last = p.fraction >= 1.0;
  if (!last && now - last_print_ < interval_) return;
  last_print_ = now;

  const double elapsed = now - start_time_;
  const double rate = elapsed > 0 ? (p.steps - start_steps_) / elapsed : 0.0;
  const int percent = last ? 100 : std::min(99, static_cast<int>(std::floor(shown_ * 100.0)));
  std::string line = "[" + phase_ + "] " + printf_string("%3.0f%%", percent);
  if (p.cycles > 0) line += "  cycle " + std::to_string(p.cycle) + "/" + std::to_string(p.cycles);
  if (p.strain) line += printf_string("  strain %.4f", *p.strain);
  if (p.mu_s) line += printf_string("  mu_s %.3f", *p.mu_s);
  line += printf_string("  step %.0f", p.steps);
  if (rate > 0) line += printf_string("  %.3g steps/s", rate);
  if (last) {
    line += "  in " + format_duration(elapsed);
  } else if (p.total_steps > 0 && rate > 0) {
    line += "  ETA " + format_duration((p.total_steps - p.steps) / rate);
  } else if (shown_ > 0 && elapsed > 0) {  // from the criteria's estimate: rough
    line += "  ETA ~" + format_duration(elapsed * (1.0 - shown_) / shown_);
  }
  if (terminal_) {
    std::fprintf(out_, "\r%s\033[K%s", line.c_str(), last ? "\n" : "");
    open_line_ = !last;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void ProgressDisplay::end_line() {
  if (!open_line_) return;
  std::fputc('\n', out_);
  std::fflush(out_);
  open_line_ = false;
}

std::string format_duration(double seconds) {
  const double s = std::max(0.0, std::round(seconds));
  char buf[32];
  if (seconds < 10)
    std::snprintf(buf, sizeof buf, "%.1f s", std::max(0.0, seconds));
  else if (s < 100)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else
    std::snprintf(buf, sizeof buf, "%.0fh%02.0fm", std::floor(s / 3600),
                  std::floor(std::fmod(s, 3600) / 60));
  return buf;
}

std::string done_line(const nlohmann::json& summary, const std::string& summary_path,
                      double wall_seconds) {
  std::string line = "done: " + summary.value("kind", std::string("run"));
  auto number = [&](const char* key) -> const nlohmann::json* {
    const auto it = summary.find(key);
    return it != summary.end() && it->is_number() ? &*it : nullptr;
  };
  if (const auto* n = number("particles")) line += ", " + n->dump() + " particles";
  if (const auto* n = number("steps")) line += ", " + n->dump() + " steps";
  if (const auto* mu = number("mu_s_mean")) {
    line += printf_string(", mu_s %.4f", mu->get<double>());
    if (const auto* sem = number("mu_s_sem"))
      line += printf_string(" +- %.4f (sem)", sem->get<double>());
  }
  if (const auto* mu = number("mu_e_mean")) line += printf_string(", mu_e %.4f", mu->get<double>());
  if (const auto* mu = number("mu_d_mean")) line += printf_string(", mu_d %.4f", mu->get<double>());
  if (const auto* e = number("energy_balance_error"))
    line += printf_string(", energy balance error %.2g", e->get<double>());
  if (summary.value("kind", std::string()) == "specimen" &&
      summary["specimen"].contains("solid_fraction_periodic"))
    line += printf_string(", solid fraction %.4f",
                          summary["specimen"]["solid_fraction_periodic"].get<double>());
  line += ", wall " + format_duration(wall_seconds) + "; wrote " + summary_path;
  return line;
}

}  // namespace gransweep
