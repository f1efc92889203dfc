# Embed the JSON Schemas into the binaries so dem-run validates with the very schema it
# was built against, wherever it is installed.
set(GRANSWEEP_SCHEMA_HEADER ${CMAKE_CURRENT_BINARY_DIR}/gransweep/embedded_schemas.hpp)
add_custom_command(
  OUTPUT ${GRANSWEEP_SCHEMA_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GRANSWEEP_SCHEMA_HEADER}
          "-DSCHEMAS=${CMAKE_CURRENT_SOURCE_DIR}/scene.schema.json$<SEMICOLON>${CMAKE_CURRENT_SOURCE_DIR}/summary.schema.json"
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene.schema.json
          ${CMAKE_CURRENT_SOURCE_DIR}/summary.schema.json ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "Embedding JSON schemas"
  VERBATIM)
add_custom_target(gransweep_schemas DEPENDS ${GRANSWEEP_SCHEMA_HEADER})
add_library(gransweep_schema_headers INTERFACE)
add_dependencies(gransweep_schema_headers gransweep_schemas)
target_include_directories(gransweep_schema_headers INTERFACE ${CMAKE_CURRENT_BINARY_DIR})
