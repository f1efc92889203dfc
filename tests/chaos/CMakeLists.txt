# The campaign service under faults (issue 8): real dem-sweep and dem-run processes driven
# by Python scripts (standard library only). Short versions here; by hand, e.g.
#   tests/chaos/chaos-campaign --duration 1800
# runs chaos rounds for half an hour.
find_program(GRANSWEEP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANSWEEP_PYTHON3)
  find_program(GRANSWEEP_PYTHON3 NAMES python3 REQUIRED)
endif()
math(EXPR chaos_timeout "600 * ${GRANSWEEP_TIMEOUT_FACTOR}")
# At least 20 kills (runner and workers, SIGKILL and SIGTERM) over 24-job campaigns.
add_test(NAME ChaosCampaign
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/chaos-campaign
                 --build ${CMAKE_BINARY_DIR} --min-kills 20)
# A full disk, a file-size limit, a truncated summary, a corrupt series, a read-only
# database (the mount-based parts need root, and say SKIPPED without it).
add_test(NAME StorageFaults
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/storage-faults
                 --build ${CMAKE_BINARY_DIR})
set_tests_properties(ChaosCampaign StorageFaults PROPERTIES
                     TIMEOUT ${chaos_timeout} LABELS chaos ENVIRONMENT OMP_NUM_THREADS=1
                     RUN_SERIAL TRUE)
