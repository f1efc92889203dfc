# The snapshots as third-party readers open them (issue 23, item 4): meshio (Debian
# python3-meshio) and ParaView's pvpython (python3-paraview), both installed by
# scripts/setup. Loading data needs no display, so pvpython runs without xvfb.
# GRANSWEEP_PYTHON3: found in tests/chaos.
find_program(GRANSWEEP_PVPYTHON NAMES pvpython)
if(NOT GRANSWEEP_PVPYTHON)
  set(GRANSWEEP_PVPYTHON pvpython)  # the test then fails, saying what is missing
endif()
add_test(NAME SnapshotsReadByMeshio
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/snapshot-readers
                 --dem-run $<TARGET_FILE:dem-run> --reader meshio)
add_test(NAME SnapshotsReadByParaView
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/snapshot-readers
                 --dem-run $<TARGET_FILE:dem-run> --reader paraview
                 --pvpython ${GRANSWEEP_PVPYTHON})
math(EXPR snapshots_timeout "300 * ${GRANSWEEP_TIMEOUT_FACTOR}")
set_tests_properties(SnapshotsReadByMeshio SnapshotsReadByParaView PROPERTIES
                     TIMEOUT ${snapshots_timeout} LABELS snapshots
                     ENVIRONMENT OMP_NUM_THREADS=1)
