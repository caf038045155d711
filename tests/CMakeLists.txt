include(GoogleTest)

# liqsph_test(NAME LABEL <unit|validation|service> SOURCES ... LIBS ...)
# One GoogleTest executable per concept, every test case registered with CTest.
# `unit_tests` builds every unit-labelled test and what it runs; `unit_tests_without_daemon`
# those that do not start liqsphd (flag DAEMON), which is what deploy/sanitize.sh builds in its
# sanitized tree: the daemon's unit tests only ask it for --help, and building the server
# there would cost CI minutes for no coverage.
add_custom_target(unit_tests)
add_custom_target(unit_tests_without_daemon)
function(liqsph_test name)
  cmake_parse_arguments(T "DAEMON" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  if(T_LABEL STREQUAL "unit")
    add_dependencies(unit_tests ${name})
    if(NOT T_DAEMON)
      add_dependencies(unit_tests_without_daemon ${name})
    endif()
  endif()
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LIQSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir core api io sim validation clients server ui)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# the unit tests that are not gtest programs run the CLI and the io sample writer
add_dependencies(unit_tests liqsph io_write_sample)
add_dependencies(unit_tests_without_daemon liqsph io_write_sample)

# libFuzzer targets (clang only, their own build folder): see tests/fuzz and deploy/fuzz.sh.
option(LIQSPH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; instruments every library)" OFF)
if(LIQSPH_FUZZ)
  add_subdirectory(fuzz)
endif()
