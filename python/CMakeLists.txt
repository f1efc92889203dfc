# The Python package gransweep (pure Python over campaign databases and run directories).
# Its sources are copied into ${CMAKE_BINARY_DIR}/python/gransweep beside _contract.py,
# which is generated here from the C++ headers that name the run directory's files and
# the exit codes: those facts are written once, in the headers.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gransweep/*.py)
set(package_dir ${CMAKE_BINARY_DIR}/python/gransweep)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${package_dir}/${name} COPYONLY)
endforeach()

# "kWorkerLog" -> "worker_log"
function(python_key out cpp_name)
  string(REGEX REPLACE "^k" "" name "${cpp_name}")
  string(REGEX REPLACE "([A-Z])" "_\\1" name "${name}")
  string(TOLOWER "${name}" name)
  string(REGEX REPLACE "^_" "" name "${name}")
  set(${out} "${name}" PARENT_SCOPE)
endfunction()

# Python dict entries ("    \"key\": value,") for every match of `pattern` in `header`,
# a regex whose two groups are the C++ name and the value.
function(python_entries out header pattern)
  file(READ ${header} text)
  string(REGEX MATCHALL "${pattern}" matches "${text}")
  if(NOT matches)
    message(FATAL_ERROR "python/CMakeLists.txt found nothing in ${header}")
  endif()
  set(entries "")
  foreach(entry ${matches})
    string(REGEX REPLACE "${pattern}" "\\1;\\2" parts "${entry}")
    list(GET parts 0 cpp_name)
    list(GET parts 1 value)
    python_key(key ${cpp_name})
    string(APPEND entries "    \"${key}\": ${value},\n")
  endforeach()
  set(${out} "${entries}" PARENT_SCOPE)
endfunction()

set(names_header ${CMAKE_SOURCE_DIR}/contract/include/gransweep/run_dir_names.hpp)
set(codes_header ${CMAKE_SOURCE_DIR}/contract/include/gransweep/exit_codes.hpp)
python_entries(GRANSWEEP_RUN_DIR_NAMES ${names_header}
               "inline constexpr const char\\* (k[A-Za-z]+) = (\"[^\"]*\")")
python_entries(GRANSWEEP_EXIT_CODES ${codes_header} "constexpr int (k[A-Za-z]+) = ([0-9]+)")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${names_header} ${codes_header})
set(GRANSWEEP_BUILD_BIN_DIRS "\"${CMAKE_BINARY_DIR}/runner\", \"${CMAKE_BINARY_DIR}/core\", \"${CMAKE_BINARY_DIR}/bench\"")
configure_file(_contract.py.in ${package_dir}/_contract.py @ONLY)

# cmake --install: P/lib/python3/dist-packages/gransweep (README, "Install").
install(DIRECTORY ${package_dir} DESTINATION lib/python3/dist-packages
        PATTERN "__pycache__" EXCLUDE)
