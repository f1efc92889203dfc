# libFuzzer targets (GRANSWEEP_FUZZ=ON, Clang only): the scene loader, the sweep loader
# and the --where parser. scripts/fuzz builds and runs them; tests/fuzz replays their
# corpus and regressions in the normal build.
set(GRANSWEEP_FUZZ_SPEC_DIR "${CMAKE_CURRENT_SOURCE_DIR}/spec_dir")

foreach(target scene_loader sweep_loader where)
  string(REPLACE "_" "-" name "fuzz-${target}")
  add_executable(${name} fuzz_${target}.cpp)
  target_link_libraries(${name} PRIVATE gransweep_runner gransweep_core)
  target_compile_definitions(${name} PRIVATE GRANSWEEP_LIBFUZZER
                                             GRANSWEEP_FUZZ_SPEC_DIR="${GRANSWEEP_FUZZ_SPEC_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
