// The one parser for untrusted JSON text: scenes, sweep specs, base scene files and the
// run-directory files the runner reads back. Beyond JSON syntax it refuses
//   - nesting deeper than kMaxJsonDepth arrays and objects (deeper documents would
//     exhaust the stack of every recursive step after parsing: copy, dump, compare),
//   - a key that appears twice in one object (nlohmann keeps the last silently),
//   - a NUL character in a key or string (it would cut a path or a name short).
// The checks run on the parser's SAX events, which do not recurse, so any text is
// refused in time and memory linear in its length.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace gransweep {

// Deepest nesting an input may have. A scene needs 4 levels (/particles/0/x/0), a sweep
// spec with an inline base about 9; 64 leaves room and keeps recursion shallow.
constexpr int kMaxJsonDepth = 64;

// Largest JSON input file read: a spec, a base or run-directory scene (a free scene of
// 2e6 particles is about 200 MB).
constexpr std::uintmax_t kMaxJsonFileBytes = 256ull << 20;

// Parses `text` as above. A syntax error throws nlohmann::json::parse_error (callers word
// it with its position); a refused document throws InvalidInput with one line
// "<at><pointer>: <problem>", the pointer into the document, at most kMaxEchoedChars of it.
nlohmann::json parse_json_input(const std::string& text, const std::string& at = "");

}  // namespace gransweep
