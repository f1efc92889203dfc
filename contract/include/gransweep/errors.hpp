// Exceptions that map onto dem-run's exit codes: InvalidInput -> 2, NumericalFailure -> 3.
#pragma once

#include <charconv>
#include <stdexcept>
#include <string>
#include <vector>

namespace gransweep {

// A number as error messages show it: shortest form, `digits` significant digits.
inline std::string format_number(double x, int digits = 6) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, digits);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(x);
}

// Bad input: every entry is one line "<json pointer>: <what was expected>".
class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(std::vector<std::string> errors)
      : std::runtime_error(join(errors)), errors_(std::move(errors)) {}
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  static std::string join(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& line : lines) out += (out.empty() ? "" : "\n") + line;
    return out;
  }
  std::vector<std::string> errors_;
};

// The run went unstable (non-finite state, overlap beyond the bound). The message names
// the step, the particle(s) and the cause.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gransweep
