// The bodies of the libFuzzer targets, as plain functions: the fuzz build wraps each in
// LLVMFuzzerTestOneInput (GRANSWEEP_LIBFUZZER), and tests/fuzz replays the corpus and
// the regressions through them in the normal build.
//
// Each returns 0 when the input was accepted or refused with the documented exception.
// Any other exception escapes, and a broken invariant of a refusal (an error line that
// names no JSON pointer, a WhereError beyond the text) throws std::logic_error.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gransweep::fuzz {

int scene_loader(const std::uint8_t* data, std::size_t size);
int sweep_loader(const std::uint8_t* data, std::size_t size);
int where(const std::uint8_t* data, std::size_t size);

}  // namespace gransweep::fuzz

// Only one target per executable defines the entry point libFuzzer calls.
#ifdef GRANSWEEP_LIBFUZZER
#define GRANSWEEP_FUZZ_ENTRY(target)                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return gransweep::fuzz::target(data, size);                                       \
  }
#else
#define GRANSWEEP_FUZZ_ENTRY(target)
#endif
