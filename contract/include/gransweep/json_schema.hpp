// Validation of a JSON document against a JSON Schema (draft 7, via valijson), reported
// as plain-worded lines "<JSON pointer>: <message>", e.g.
//   /contact/mu_p: expected a number >= 0 and <= 10, got -1
//   /contact/mup: unknown key (allowed: kn, ks, kr, ...)
//   /box/size: missing required key
// The document root is printed as "/" so that no line starts with ":".
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace gransweep {

// Returns one line per error (empty when doc is valid), most specific errors only.
// Each distinct schema text is parsed once and cached (by content, so a temporary
// string's c_str() is fine). Thread-safe. Throws std::invalid_argument when schema_text
// is not a usable schema (a bug, not bad input).
std::vector<std::string> validate_against_schema(const nlohmann::json& doc,
                                                 const char* schema_text);

// RFC 6901 pointer for the given reference tokens ("" for none).
std::string json_pointer(const std::vector<std::string>& tokens);

}  // namespace gransweep
