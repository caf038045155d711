# Service tests: each starts a real liqsphd on loopback (free port, temporary data dir).
set(LIQSPH_SERVICE_PYTHON "/usr/bin/python3" CACHE FILEPATH "Interpreter with h5py for the service tests")
set(_svc_defs
  LIQSPHD_BIN="$<TARGET_FILE:liqsphd>"
  LIQSPH_CLI="$<TARGET_FILE:liqsph>"
  LIQSPH_PYTHON="${LIQSPH_SERVICE_PYTHON}")

# every tests/server/<area>_test.cpp but the unit tests below (no daemon serves in them)
file(GLOB _svc_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM _svc_sources cli_help_test.cpp openmp_env_test.cpp event_log_tailer_test.cpp slurm_parts_test.cpp
  slurm_executor_test.cpp)
foreach(source ${_svc_sources})
  string(REGEX REPLACE "_test\\.cpp$" "" t ${source})
  liqsph_test(service_${t} LABEL service TIMEOUT 180
    SOURCES ${t}_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(service_${t} PRIVATE ${_svc_defs})
  add_dependencies(service_${t} liqsphd liqsph)
endforeach()

# --help / --version of both programs: no daemon serves, so it is a unit test.
liqsph_test(cli_help_test DAEMON LABEL unit TIMEOUT 60 SOURCES cli_help_test.cpp)
target_compile_definitions(cli_help_test PRIVATE ${_svc_defs})
add_dependencies(cli_help_test liqsphd liqsph)

# OpenMP wait policy and thread counts of both programs, as libgomp reports them.
liqsph_test(openmp_env_test DAEMON LABEL unit TIMEOUT 60 SOURCES openmp_env_test.cpp)
target_compile_definitions(openmp_env_test PRIVATE ${_svc_defs})
add_dependencies(openmp_env_test liqsphd liqsph)

# Issue 14 §1: following a run's NDJSON event log as it grows.
liqsph_test(event_log_tailer_test LABEL unit SOURCES event_log_tailer_test.cpp LIBS liqsphd_lib liqsph_cli_lib)

# Issue 14 §1: the Slurm executor's parts that need no cluster.
liqsph_test(slurm_parts_test LABEL unit SOURCES slurm_parts_test.cpp LIBS liqsphd_lib)

# Issue 14 §2: the Slurm executor against a real Slurm on this host (deploy/slurm-local.sh);
# skipped, saying why, where none can start. Label slurm (`ctest -L slurm`); one at a time,
# as each brings the local cluster up and down.
add_executable(service_slurm_executor slurm_executor_test.cpp)
target_link_libraries(service_slurm_executor PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(service_slurm_executor PRIVATE LIQSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${_svc_defs})
add_dependencies(service_slurm_executor liqsphd liqsph)
gtest_discover_tests(service_slurm_executor
  PROPERTIES LABELS slurm TIMEOUT 900 RESOURCE_LOCK local_slurm
  DISCOVERY_TIMEOUT 60)
