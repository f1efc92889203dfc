// Fuzz target: the sweep spec loader (schema, pointers, expansion, every job's scene).
// Relative base paths resolve against fuzz/spec_dir, which holds a few valid scenes and
// two broken ones; the loader only reads files, so the fuzzer never writes any.
#include <string>

#include "fuzz_targets.hpp"
#include "gransweep/errors.hpp"
#include "invalid_input_check.hpp"
#include "sweep_spec.hpp"

#ifndef GRANSWEEP_FUZZ_SPEC_DIR
#error "GRANSWEEP_FUZZ_SPEC_DIR must name fuzz/spec_dir"
#endif

namespace gransweep::fuzz {

int sweep_loader(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    runner::load_sweep_text(text, GRANSWEEP_FUZZ_SPEC_DIR);
  } catch (const InvalidInput& e) {
    check_invalid_input(e);
  }
  return 0;
}

}  // namespace gransweep::fuzz

GRANSWEEP_FUZZ_ENTRY(sweep_loader)
