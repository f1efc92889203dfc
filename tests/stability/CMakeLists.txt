# Stability suite (issue 6, part 2): hard cases that must stay numerically stable, each
# asserting physical numbers. ctest -L stability runs it alone.
add_executable(gransweep_stability_tests
  stability_support.cpp
  test_hard_shear.cpp
  test_hard_contacts.cpp
  test_time_step_limits.cpp
  test_violent_impact.cpp
  test_contact_search.cpp
  test_periodic_crossing.cpp
  test_cyclic_long.cpp
  test_quasistatic_convergence.cpp
  test_servo_extremes.cpp
  test_resume_hard.cpp
)
target_include_directories(gransweep_stability_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
# gransweep_hdf5: stability_support.cpp reads series.h5 itself.
target_link_libraries(gransweep_stability_tests PRIVATE gransweep_core gransweep_hdf5
                                                        GTest::gtest_main)
target_compile_definitions(gransweep_stability_tests PRIVATE
  DEM_RUN_PATH="$<TARGET_FILE:dem-run>"
  GRANSWEEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(gransweep_stability_tests dem-run)
include(GoogleTest)
# One OpenMP thread per test process, as in tests/: ctest runs two at once on two cores.
math(EXPR test_timeout "300 * ${GRANSWEEP_TIMEOUT_FACTOR}")
gtest_discover_tests(gransweep_stability_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${test_timeout} LABELS stability ENVIRONMENT OMP_NUM_THREADS=1)
