# The clients without a daemon: the CLI's SSE parser, URLs, resumable downloads and remote
# commands against a scripted server (stub_server.hpp); the Python client against an
# http.server stub. End-to-end tests against liqsphd are the service's (tests/server).
liqsph_test(cli_case_input_test LABEL unit
  SOURCES case_input_test.cpp
  LIBS liqsph_cli_lib liqsph_api)

liqsph_test(cli_remote_test LABEL unit
  SOURCES sse_parser_test.cpp url_test.cpp download_test.cpp remote_commands_test.cpp
  LIBS liqsph_cli_lib)

set(LIQSPH_CLIENT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Interpreter for the Python client's tests")
if(EXISTS ${LIQSPH_CLIENT_PYTHON} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_python_client.py)
  add_test(NAME python_client_test
    COMMAND ${LIQSPH_CLIENT_PYTHON} -m unittest -v test_python_client
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_client_test PROPERTIES
    LABELS unit TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python;PYTHONDONTWRITEBYTECODE=1")
endif()

# clients/python/liqsph_results.py (numpy views of a result file) on the io sample and a
# short dam break run by the CLI.
if(EXISTS ${LIQSPH_CLIENT_PYTHON})
  add_test(NAME python_results_test
    COMMAND ${LIQSPH_CLIENT_PYTHON} -m unittest -v test_python_results
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_results_test PROPERTIES
    LABELS unit TIMEOUT 120 FIXTURES_REQUIRED io_h5py_sample
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python;PYTHONDONTWRITEBYTECODE=1;LIQSPH_SAMPLE_H5=${CMAKE_BINARY_DIR}/tests/io/h5py_sample/results.h5;LIQSPH_CLI=$<TARGET_FILE:liqsph>;LIQSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# Issue 14 §1: the run's own NDJSON event log (liqsph run --events).
liqsph_test(cli_event_log_test LABEL unit
  SOURCES event_log_test.cpp
  LIBS liqsph_cli_lib liqsph_api liqsph_core)
