// The contract of an InvalidInput from the scene and sweep loaders: at least one line,
// and each line starts with the JSON pointer of the field it is about.
#pragma once

#include <stdexcept>
#include <string>

#include "gransweep/errors.hpp"

namespace gransweep::fuzz {

inline void check_invalid_input(const InvalidInput& e) {
  if (e.errors().empty()) throw std::logic_error("InvalidInput without an error line");
  for (const std::string& line : e.errors()) {
    if (line.empty() || line[0] != '/' || line.find(": ") == std::string::npos) {
      throw std::logic_error("InvalidInput line names no JSON pointer: " + line);
    }
  }
}

}  // namespace gransweep::fuzz
