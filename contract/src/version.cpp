// Only this file sees the version, so a new commit recompiles one file.
#include "gransweep/version.hpp"

namespace gransweep {

const char* code_version() {
  return GRANSWEEP_VERSION;
}

const char* compiler_name() {
  return GRANSWEEP_COMPILER;
}

std::string version_line(const std::string& program) {
  return program + " " + code_version() + " (" + compiler_name() + ")";
}

}  // namespace gransweep
