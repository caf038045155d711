# libFuzzer targets for the two parsers that face the network: the case parser (+ the
# daemon's admission limits) and the HTTP request parser (+ the router on a real Service).
# Built only with -DLIQSPH_FUZZ=ON, in a build folder of its own: the project's libraries
# are then compiled with coverage instrumentation and ASan/UBSan, which no other build
# wants. deploy/fuzz.sh configures, builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LIQSPH_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

# UB aborts (no recovery), so that libFuzzer records it as a crash with its input.
set(LIQSPH_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# Instrument the code under test, the case parser and the daemon: coverage without
# libFuzzer's main, and the sanitizers. The engine (liqsph_core, liqsph_io) is left as it is:
# the targets only reach its types, its rheology registry and one start-up run, and its
# Eigen-heavy kernels take many times longer to build with ASan and UBSan. Every executable
# that links the instrumented libraries gets the sanitizer runtimes.
foreach(lib liqsph_api liqsphd_lib)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${LIQSPH_FUZZ_SANITIZERS})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

function(liqsph_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${LIQSPH_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${LIQSPH_FUZZ_SANITIZERS})
  target_compile_definitions(${name} PRIVATE LIQSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

liqsph_fuzz_target(fuzz_case_parser liqsphd_lib)
liqsph_fuzz_target(fuzz_http_request liqsphd_lib)
