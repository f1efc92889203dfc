# One generated file per composition of contact models of the contract's list
# (GRANSWEEP_COMPILED_COMPOSITIONS, contract/CMakeLists.txt): its contact kernels, about
# 45 s of compiling each.
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(contact_kernel_sources)
set(index 0)
foreach(entry IN LISTS GRANSWEEP_COMPILED_COMPOSITIONS)
  string(REPLACE "/" ";" parts "${entry}")
  list(GET parts 0 GS_NORMAL)
  list(GET parts 1 GS_TANGENTIAL)
  list(GET parts 2 GS_TWISTING)
  configure_file(src/contact_kernels.cpp.in ${generated}/contact_kernels_${index}.cpp @ONLY)
  list(APPEND contact_kernel_sources ${generated}/contact_kernels_${index}.cpp)
  math(EXPR index "${index} + 1")
endforeach()

# The HDF5 helpers and the series file: the kernel's files are written through them, and
# dem-sweep serve reads a run's series.h5 with them, without linking the kernel.
add_library(gransweep_hdf5_io src/h5_helpers.cpp src/series_file.cpp)
target_include_directories(gransweep_hdf5_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gransweep_hdf5_io PUBLIC gransweep_contract PRIVATE gransweep_hdf5)

add_library(gransweep_core
  ${contact_kernel_sources}
  src/compiled_contact_models.cpp
  src/contact_models.cpp
  src/scene_check.cpp
  src/scene_loader.cpp
  src/layer_structure.cpp
  src/stable_dt.cpp
  src/neighbor_list.cpp
  src/system.cpp
  src/system_contacts.cpp
  src/parallel.cpp
  src/summary.cpp
  src/free_run.cpp
  src/progress_display.cpp
  src/state_file.cpp
  src/snapshot_file.cpp
  src/specimen.cpp
  src/specimen_tiling.cpp
  src/spatial_order.cpp
  src/shear_series.cpp
  src/shear_run.cpp
  src/continue_run.cpp
  src/blocking_error.cpp
  src/mser.cpp
  src/run_plan.cpp
)
target_include_directories(gransweep_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gransweep_core PUBLIC gransweep_contract gransweep_hdf5_io
                                            OpenMP::OpenMP_CXX)
# PRIVATE: only src/ includes <H5Cpp.h> (h5_helpers.hpp); the public headers
# (state_file.hpp, series_file.hpp, snapshot_file.hpp) name no HDF5 type.
target_link_libraries(gransweep_core PRIVATE gransweep_hdf5)

add_executable(dem-run apps/dem_run.cpp)
target_link_libraries(dem-run PRIVATE gransweep_core CLI11::CLI11)
