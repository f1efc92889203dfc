add_executable(gransweep_runner_tests
  test_sha256.cpp
  test_sweep_spec.cpp
  test_scene_identity.cpp
  test_dem_sweep_cli.cpp
  test_core_count.cpp
  test_run_display.cpp
)
# The kernel too, for the tests only: they load scenes as dem-run does (gransweep/scene.hpp,
# with the run plan) to compare with what the runner made of them.
target_link_libraries(gransweep_runner_tests PRIVATE gransweep_runner gransweep_core
                                                     GTest::gtest_main)
target_compile_definitions(gransweep_runner_tests PRIVATE
  DEM_SWEEP_PATH="$<TARGET_FILE:dem-sweep>"
  GRANSWEEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(gransweep_runner_tests dem-sweep)
include(GoogleTest)
math(EXPR test_timeout "300 * ${GRANSWEEP_TIMEOUT_FACTOR}")
gtest_discover_tests(gransweep_runner_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${test_timeout} ENVIRONMENT OMP_NUM_THREADS=1)

# dem-sweep query, results_by_params and the --where parser.
target_sources(gransweep_runner_tests PRIVATE test_query.cpp test_query_where.cpp test_point_view.cpp
                                              test_migrations.cpp
                                              test_hostile_inputs.cpp
                                              test_precision.cpp test_result_columns.cpp)

# dem-sweep run, retry, cancel: real dem-sweep and dem-run processes.
target_sources(gransweep_runner_tests PRIVATE test_run.cpp)
add_dependencies(gransweep_runner_tests dem-run)

# Shared specimen jobs: one preparation for the shear jobs that prepare the same specimen.
target_sources(gransweep_runner_tests PRIVATE test_shared_specimen.cpp)
target_compile_definitions(gransweep_runner_tests PRIVATE DEM_RUN_PATH="$<TARGET_FILE:dem-run>")
target_include_directories(gransweep_runner_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests
                                                   ${CMAKE_BINARY_DIR}/runner)

# dem-sweep links the contract library and not the kernel (no OpenMP runtime, none of the
# kernel's symbols); the same check run on dem-run must find both.
add_test(NAME RunnerLinksNoKernel
         COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:dem-sweep> -DKERNEL=$<TARGET_FILE:dem-run>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/links_no_kernel.cmake)
set_tests_properties(RunnerLinksNoKernel PROPERTIES TIMEOUT 60)
