# The campaign service: sweep specs, the SQLite campaign database and dem-sweep. It meets
# the kernel only through the contract (contract/: scene parsing and identity, run-dir
# names, exit codes) and dem-run's command line and run directories, and links no kernel
# (ctest RunnerLinksNoKernel).
find_package(SQLite3 REQUIRED)

#The sweep schema and the database schema are embedded, so dem - sweep validates with and
#creates exactly what it was built against.
set(GRANSWEEP_RUNNER_EMBED ${CMAKE_CURRENT_BINARY_DIR}/gransweep/runner_embedded.hpp)
set(GRANSWEEP_RUNNER_EMBED_FILES ${CMAKE_CURRENT_SOURCE_DIR}/sweep.schema.json
                                 ${CMAKE_CURRENT_SOURCE_DIR}/schema.sql)
add_custom_command(
  OUTPUT ${GRANSWEEP_RUNNER_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GRANSWEEP_RUNNER_EMBED}
          "-DNAMES=kSweepSchema$<SEMICOLON>kSchemaSql"
          "-DFILES=${CMAKE_CURRENT_SOURCE_DIR}/sweep.schema.json$<SEMICOLON>${CMAKE_CURRENT_SOURCE_DIR}/schema.sql"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${GRANSWEEP_RUNNER_EMBED_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding the sweep schema and the campaign database schema"
  VERBATIM)
# The migrations of the database (runner/migrations/NNNN_name.sql), in number order.
file(GLOB GRANSWEEP_MIGRATIONS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/migrations/*.sql)
set(GRANSWEEP_MIGRATIONS_EMBED ${CMAKE_CURRENT_BINARY_DIR}/gransweep/runner_migrations.hpp)
string(REPLACE ";" "$<SEMICOLON>" migration_files "${GRANSWEEP_MIGRATIONS}")
add_custom_command(
  OUTPUT ${GRANSWEEP_MIGRATIONS_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GRANSWEEP_MIGRATIONS_EMBED} "-DFILES=${migration_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  DEPENDS ${GRANSWEEP_MIGRATIONS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  COMMENT "Embedding the campaign database's migrations"
  VERBATIM)
add_custom_target(gransweep_runner_embed DEPENDS ${GRANSWEEP_RUNNER_EMBED}
                                                 ${GRANSWEEP_MIGRATIONS_EMBED})

add_library(gransweep_runner
  sqlite_statement.cpp
  resolved_scene.cpp
  sweep_spec.cpp
  run_plan_check.cpp
  precision.cpp
  campaign_db.cpp
  migration.cpp
)
add_dependencies(gransweep_runner gransweep_runner_embed)
target_include_directories(gransweep_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gransweep_runner PUBLIC gransweep_contract SQLite::SQLite3)

add_executable(dem-sweep apps/dem_sweep.cpp)
target_link_libraries(dem-sweep PRIVATE gransweep_runner CLI11::CLI11)

#Queries over the generated views results_by_params and results_by_point(dem - sweep
#query); Boost.Math(header - only) gives the t quantiles of the point intervals.
find_package(Boost 1.74 REQUIRED)
target_sources(gransweep_runner PRIVATE results_view.cpp result_columns.cpp point_view.cpp t_quantile.cpp
                                        where_parser.cpp query.cpp)
target_link_libraries(gransweep_runner PRIVATE Boost::headers)
target_sources(dem-sweep PRIVATE query_command.cpp)

#The local executor(dem - sweep run, retry, cancel) : runner lock, worker pool, ingest.
target_sources(gransweep_runner PRIVATE runner_lock.cpp ingest.cpp run_dir.cpp
                                        disk_reserve.cpp job_queue.cpp
                                        command.cpp worker_command.cpp worker_process.cpp run_display.cpp core_count.cpp
                                        executor.cpp
                                        slurm_executor.cpp)
target_sources(dem-sweep PRIVATE executor_command.cpp)
#Fallback location of the worker : the dem - run this build makes.
set_property(SOURCE executor.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             GRANSWEEP_DEM_RUN_PATH="$<TARGET_FILE:dem-run>")
add_dependencies(dem-sweep dem-run)

# dem-sweep serve: the read-only campaign dashboard (cpp-httplib, Debian libcpp-httplib-dev).
# Its pages, styles and scripts (runner/dashboard/) are embedded, so the binary serves
# nothing from disk but run-directory files and needs no network.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(GRANSWEEP_DASHBOARD_EMBED ${CMAKE_CURRENT_BINARY_DIR}/gransweep/dashboard_embedded.hpp)
set(GRANSWEEP_DASHBOARD_NAMES kCampaignsHtml kCampaignHtml kJobHtml kDashboardCss kCommonJs
                              kPlotJs kCampaignsJs kCampaignJs kJobJs)
set(GRANSWEEP_DASHBOARD_FILES campaigns.html campaign.html job.html dashboard.css common.js
                              plot.js campaigns.js campaign.js job.js)
list(TRANSFORM GRANSWEEP_DASHBOARD_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/)
string(REPLACE ";" "$<SEMICOLON>" dashboard_names "${GRANSWEEP_DASHBOARD_NAMES}")
string(REPLACE ";" "$<SEMICOLON>" dashboard_files "${GRANSWEEP_DASHBOARD_FILES}")
add_custom_command(
  OUTPUT ${GRANSWEEP_DASHBOARD_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GRANSWEEP_DASHBOARD_EMBED} "-DNAMES=${dashboard_names}"
          "-DFILES=${dashboard_files}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${GRANSWEEP_DASHBOARD_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding the dashboard's pages and scripts"
  VERBATIM)
add_custom_target(gransweep_dashboard_embed DEPENDS ${GRANSWEEP_DASHBOARD_EMBED})
target_sources(gransweep_runner PRIVATE serve_api.cpp serve_run_dir.cpp)
# The series API reads a run's series.h5 (core/include/gransweep/series_file.hpp).
target_link_libraries(gransweep_runner PRIVATE gransweep_hdf5_io)
target_sources(dem-sweep PRIVATE serve_command.cpp serve_http.cpp)
add_dependencies(dem-sweep gransweep_dashboard_embed)
target_include_directories(dem-sweep PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dem-sweep PRIVATE PkgConfig::HTTPLIB)
