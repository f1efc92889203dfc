// Text from an input (a key, a path, a campaign name, a worker's log) as it may appear in
// an error message or on a terminal: bounded in length and free of control characters.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace gransweep {

// Longest piece of input text an error message echoes.
constexpr std::size_t kMaxEchoedChars = 200;
// Longest error line printed: a line echoes a few values.
constexpr std::size_t kMaxErrorLineChars = 1000;

// s cut to at most `limit` bytes (between UTF-8 characters), with "..." when it was cut.
std::string clipped(std::string_view s, std::size_t limit = kMaxEchoedChars);

// s with every control character (C0, DEL; ESC, CR and LF included) written as an escape
// ("\x1b", "\r", "\n"), so that it cannot move the cursor, recolour or forge lines.
std::string printable(std::string_view s);

// printable(clipped(s)): input text as an error message or status line shows it.
std::string echoed(std::string_view s, std::size_t limit = kMaxEchoedChars);

}  // namespace gransweep
