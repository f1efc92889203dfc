# Replays fuzz/corpus/<target>/ and fuzz/regressions/<target>/ through the fuzz targets'
# bodies, in the normal build and without libFuzzer.
add_executable(test_fuzz_replay
  test_fuzz_replay.cpp
  ${CMAKE_SOURCE_DIR}/fuzz/fuzz_scene_loader.cpp
  ${CMAKE_SOURCE_DIR}/fuzz/fuzz_sweep_loader.cpp
  ${CMAKE_SOURCE_DIR}/fuzz/fuzz_where.cpp
)
target_include_directories(test_fuzz_replay PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_link_libraries(test_fuzz_replay PRIVATE gransweep_runner gransweep_core GTest::gtest_main)
target_compile_definitions(test_fuzz_replay PRIVATE
  GRANSWEEP_FUZZ_DIR="${CMAKE_SOURCE_DIR}/fuzz"
  GRANSWEEP_FUZZ_SPEC_DIR="${CMAKE_SOURCE_DIR}/fuzz/spec_dir")
include(GoogleTest)
math(EXPR test_timeout "120 * ${GRANSWEEP_TIMEOUT_FACTOR}")
gtest_discover_tests(test_fuzz_replay DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${test_timeout} ENVIRONMENT OMP_NUM_THREADS=1)
