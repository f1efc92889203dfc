# The Slurm executor against a real single-node Slurm cluster (start-local-slurm installs
# and starts munged, slurmctld and slurmd; needs root, else the test is skipped).
# GRANSWEEP_PYTHON3: found in tests/chaos (a cache variable).
math(EXPR slurm_timeout "600 * ${GRANSWEEP_TIMEOUT_FACTOR}")
add_test(NAME SlurmExecutor
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test-slurm-executor
                 --build ${CMAKE_BINARY_DIR})
set_tests_properties(SlurmExecutor PROPERTIES TIMEOUT ${slurm_timeout} LABELS slurm
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE ENVIRONMENT OMP_NUM_THREADS=1)
