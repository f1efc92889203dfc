# Paper validation (issue 7): a few small shear runs that assert the findings of the
# paper that follow from the physics. One ctest entry (not one per TEST) so the runs are
# made once and shared by every assertion; ctest -L paper runs it alone.
add_executable(gransweep_paper_tests
  ../stability/stability_support.cpp
  test_paper_trends.cpp
)
target_include_directories(gransweep_paper_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests
                           ${CMAKE_SOURCE_DIR}/tests/stability)
target_link_libraries(gransweep_paper_tests PRIVATE gransweep_core GTest::gtest_main)
target_compile_definitions(gransweep_paper_tests PRIVATE
  DEM_RUN_PATH="$<TARGET_FILE:dem-run>"
  GRANSWEEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
math(EXPR test_timeout "900 * ${GRANSWEEP_TIMEOUT_FACTOR}")
add_test(NAME PaperTrends COMMAND gransweep_paper_tests)
set_tests_properties(PaperTrends PROPERTIES TIMEOUT ${test_timeout} LABELS paper
                     ENVIRONMENT OMP_NUM_THREADS=1)
