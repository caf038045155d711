# liqsphd: the simulation service (HTTP API, SQLite job queue, workers, live streams).
find_package(Boost 1.74 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

# The dashboard (server/ui/), compiled in as strings: server/ui/embed_assets.cmake.
set(LIQSPH_UI_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/ui/index.html ${CMAKE_CURRENT_SOURCE_DIR}/ui/canvas.js ${CMAKE_CURRENT_SOURCE_DIR}/ui/dashboard.js
  ${CMAKE_CURRENT_SOURCE_DIR}/ui/dashboard.css ${CMAKE_CURRENT_SOURCE_DIR}/ui/favicon.svg)
set(LIQSPH_UI_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/ui_assets.cpp)
string(REPLACE ";" "\\;" LIQSPH_UI_ASSET_LIST "${LIQSPH_UI_ASSETS}")
add_custom_command(OUTPUT ${LIQSPH_UI_SOURCE}
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${LIQSPH_UI_ASSET_LIST}" -DOUT=${LIQSPH_UI_SOURCE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/embed_assets.cmake
  DEPENDS ${LIQSPH_UI_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/ui/embed_assets.cmake
  COMMENT "Embedding the dashboard (server/ui)")

# Route handlers are globbed (server/routes_<area>.cpp), so a new area is its file, its line
# in server/router.cpp and its declaration in server/routes.hpp (CONTRIBUTING.md).
file(GLOB LIQSPH_ROUTE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/routes_*.cpp)
add_library(liqsphd_lib STATIC
  ${LIQSPH_UI_SOURCE}
  ${LIQSPH_ROUTE_SOURCES}
  admission.cpp
  config.cpp
  disk_guard.cpp
  event_hub.cpp
  event_log_tailer.cpp
  event_shaping.cpp
  http_server.cpp
  job_json.cpp
  job_sink.cpp
  job_store.cpp
  job_store_events.cpp
  job_store_studies.cpp
  job_store_costs.cpp
  job_store_executor.cpp
  job_store_recovery.cpp
  metrics.cpp
  probe_reader.cpp
  problem.cpp
  request_checks.cpp
  router.cpp
  study_state.cpp
  study_stream_session.cpp
  snapshot_reader.cpp
  sqlite.cpp
  startup.cpp
  stream_session.cpp
  slurm_cli.cpp
  slurm_dispatch.cpp
  slurm_executor.cpp
  slurm_follow.cpp
  slurm_submission.cpp
  subprocess.cpp
  workers.cpp)
target_include_directories(liqsphd_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(liqsphd_lib PUBLIC liqsph_api liqsph_io liqsph_core Boost::boost SQLite::SQLite3
  Threads::Threads OpenMP::OpenMP_CXX)
target_compile_definitions(liqsphd_lib PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW)

add_executable(liqsphd main.cpp)
target_link_libraries(liqsphd PRIVATE liqsphd_lib)
# Where /cases finds the shipped cases when neither the config nor a flag says.
target_compile_definitions(liqsphd PRIVATE LIQSPH_DEFAULT_CASES_DIR="${PROJECT_SOURCE_DIR}/cases"
  LIQSPH_VERSION="${PROJECT_VERSION}")
