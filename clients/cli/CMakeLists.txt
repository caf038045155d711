# `liqsph`: the command-line front end: run and validate locally; submit, status, watch and
# fetch against a liqsphd daemon over HTTP (Boost.Beast, headers only).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# Everything but main(), so that the unit tests link the same code (tests/clients).
add_library(liqsph_cli_lib STATIC
  progress_printer.cpp
  url.cpp
  sse_parser.cpp
  http_client.cpp
  download.cpp
  remote_commands.cpp
  watch_command.cpp
  study_command.cpp
  estimate_command.cpp
  case_input.cpp
  plot_command.cpp
  event_log.cpp)
target_include_directories(liqsph_cli_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(liqsph_cli_lib PUBLIC liqsph_api liqsph_core liqsph_io nlohmann_json::nlohmann_json Boost::boost
  Threads::Threads)
# liqsph study: a base case named in a study is looked up here last (study_command.hpp)
target_compile_definitions(liqsph_cli_lib PRIVATE LIQSPH_SOURCE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")

add_executable(liqsph main.cpp)
target_link_libraries(liqsph PRIVATE liqsph_cli_lib liqsph_api liqsph_io liqsph_core)
target_compile_definitions(liqsph PRIVATE LIQSPH_VERSION="${PROJECT_VERSION}")
install(TARGETS liqsph RUNTIME DESTINATION bin)
