# OpenSSL's libcrypto for SHA-256 (src/sha256.cpp).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# The compositions of contact models ("normal/tangential/twisting", the names of
# include/gransweep/contact_models/registry.hpp) the contact kernels are compiled for, one
# generated file each (about 45 s of compiling per entry). The default composition is
# always compiled; a scene that needs another is refused at load, naming the entry to add.
set(GRANSWEEP_CONTACT_MODELS
    "walton_braun/linear/separate;walton_braun/linear/coupled;hertz/linear/separate;hertz/mindlin/separate;hertz/mindlin/coupled"
    CACHE STRING "Compositions of contact models to compile kernels for")
set(contact_models "walton_braun/linear/separate" ${GRANSWEEP_CONTACT_MODELS})
list(REMOVE_DUPLICATES contact_models)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(contact_kernel_sources)
set(GS_ENTRIES "")
set(index 0)
foreach(entry IN LISTS contact_models)
  string(REPLACE "/" ";" parts "${entry}")
  list(LENGTH parts count)
  if(NOT count EQUAL 3)
    message(FATAL_ERROR "GRANSWEEP_CONTACT_MODELS: \"${entry}\" is not normal/tangential/twisting")
  endif()
  list(GET parts 0 GS_NORMAL)
  list(GET parts 1 GS_TANGENTIAL)
  list(GET parts 2 GS_TWISTING)
  configure_file(src/contact_kernels.cpp.in ${generated}/contact_kernels_${index}.cpp @ONLY)
  list(APPEND contact_kernel_sources ${generated}/contact_kernels_${index}.cpp)
  string(APPEND GS_ENTRIES "      entry<NormalModels::index_of(\"${GS_NORMAL}\"), "
         "TangentialModels::index_of(\"${GS_TANGENTIAL}\"), "
         "TwistingModels::index_of(\"${GS_TWISTING}\")>(),\n")
  math(EXPR index "${index} + 1")
endforeach()
configure_file(src/compiled_contact_models.cpp.in ${generated}/compiled_contact_models_list.cpp
               @ONLY)

add_library(gransweep_core
  ${contact_kernel_sources}
  ${generated}/compiled_contact_models_list.cpp
  src/compiled_contact_models.cpp
  src/contact_models.cpp
  src/scene_loader.cpp
  src/scene_fields.cpp
  src/layer_structure.cpp
  src/json_schema.cpp
  src/json_input.cpp
  src/message_text.cpp
  src/stable_dt.cpp
  src/neighbor_list.cpp
  src/system.cpp
  src/system_contacts.cpp
  src/parallel.cpp
  src/summary.cpp
  src/free_run.cpp
  src/progress_display.cpp
  src/h5_helpers.cpp
  src/state_file.cpp
  src/series_file.cpp
  src/snapshot_file.cpp
  src/specimen.cpp
  src/specimen_tiling.cpp
  src/shear_series.cpp
  src/shear_run.cpp
  src/continue_run.cpp
  src/progress_file.cpp
  src/blocking_error.cpp
  src/mser.cpp
  src/sha256.cpp
  src/run_outputs.cpp
  src/run_plan.cpp
  src/input_file.cpp
)
target_include_directories(gransweep_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${VALIJSON_INCLUDE_DIR}
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gransweep_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                            OpenMP::OpenMP_CXX gransweep_schema_headers)
# Eigen's small fixed-size expressions must inline into the contact loop; GCC's own
# heuristics give up on them in a function that large and call them out of line.
target_compile_definitions(gransweep_core PUBLIC
  "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
# PRIVATE: only src/ includes <H5Cpp.h> (h5_helpers.hpp); the public headers
# (state_file.hpp, series_file.hpp, snapshot_file.hpp) name no HDF5 type.
target_link_libraries(gransweep_core PRIVATE gransweep_hdf5)
target_link_libraries(gransweep_core PRIVATE OpenSSL::Crypto)
# Only summary.cpp sees the version, so a new commit recompiles one file, not the kernel.
set_source_files_properties(src/summary.cpp PROPERTIES COMPILE_DEFINITIONS
  "GRANSWEEP_VERSION=\"${GRANSWEEP_GIT_DESCRIBE}\";GRANSWEEP_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"")

add_executable(dem-run apps/dem_run.cpp)
target_link_libraries(dem-run PRIVATE gransweep_core CLI11::CLI11)
