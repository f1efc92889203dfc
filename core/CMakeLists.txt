add_library(gransweep_core
  src/scene_loader.cpp
  src/json_schema.cpp
  src/stable_dt.cpp
  src/neighbor_list.cpp
  src/system.cpp
  src/summary.cpp
  src/free_run.cpp
)
target_include_directories(gransweep_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${VALIJSON_INCLUDE_DIR})
target_link_libraries(gransweep_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                            OpenMP::OpenMP_CXX gransweep_schema_headers)
target_compile_definitions(gransweep_core PRIVATE
  GRANSWEEP_VERSION="${GRANSWEEP_GIT_DESCRIBE}"
  GRANSWEEP_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

add_executable(dem-run apps/dem_run.cpp)
target_link_libraries(dem-run PRIVATE gransweep_core CLI11::CLI11)
