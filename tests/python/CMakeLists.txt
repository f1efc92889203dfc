# The Python package (python/gransweep), tested by pytest against real dem-sweep and
# dem-run processes of this build, and from a `cmake --install` into a fresh prefix.
find_program(GRANSWEEP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
math(EXPR python_timeout "600 * ${GRANSWEEP_TIMEOUT_FACTOR}")
add_test(NAME PythonPackage
         COMMAND ${GRANSWEEP_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME PythonPackageFromInstall
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/install-check
                 --build ${CMAKE_BINARY_DIR})
set_tests_properties(PythonPackage PythonPackageFromInstall PROPERTIES
                     TIMEOUT ${python_timeout} LABELS python
                     ENVIRONMENT "OMP_NUM_THREADS=1;GRANSWEEP_BUILD=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_BINARY_DIR}/python")
