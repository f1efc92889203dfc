# dem-sweep serve in a real headless browser (issue 24): Debian's chromium and
# chromium-driver driven by python3-selenium (scripts/setup installs them). Screenshots
# of each page are kept in the scratch directory below.
find_program(GRANSWEEP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANSWEEP_PYTHON3)
  find_program(GRANSWEEP_PYTHON3 NAMES python3 REQUIRED)
endif()
math(EXPR dashboard_timeout "300 * ${GRANSWEEP_TIMEOUT_FACTOR}")
add_test(NAME DashboardBrowser
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard-test
                 --build ${CMAKE_BINARY_DIR} --scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(DashboardBrowser PROPERTIES TIMEOUT ${dashboard_timeout}
                     LABELS dashboard ENVIRONMENT OMP_NUM_THREADS=1)
