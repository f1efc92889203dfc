// The code version (git describe at configure time) and the compiler, as every program
// prints them for --version and dem-run stamps them into each summary's provenance.
#pragma once

#include <string>

namespace gransweep {

const char* code_version();
const char* compiler_name();

// What --version prints: "<program> <git describe> (<compiler>)".
std::string version_line(const std::string& program);

}  // namespace gransweep
