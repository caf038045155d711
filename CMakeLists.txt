cmake_minimum_required(VERSION 3.25)
project(liqsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Anything timed is built optimised; use -DCMAKE_BUILD_TYPE=Debug to debug.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# The tests, and GoogleTest with them, only where asked for (a packaging build can say OFF).
option(BUILD_TESTING "Build the tests (needs GoogleTest)" ON)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
# muparser: initial fields as expressions of x, y, z (core/scene/initial_fields.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

add_compile_options(-Wall -Wextra -Wpedantic)
option(LIQSPH_WERROR "Treat compiler warnings as errors" OFF)
if(LIQSPH_WERROR)
  add_compile_options(-Werror)
endif()
# Sanitizers for a checking build, e.g. -DCMAKE_BUILD_TYPE=Debug -DLIQSPH_SANITIZE=address,undefined
# (deploy/sanitize.sh). Every target, so a report points at our code, not a library boundary.
set(LIQSPH_SANITIZE "" CACHE STRING "Sanitizers to build with: address, undefined, or address,undefined")
if(LIQSPH_SANITIZE)
  add_compile_options(-fsanitize=${LIQSPH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${LIQSPH_SANITIZE})
endif()

# The instruction set of every target (issue 15). 'auto', the default: AVX2 and FMA where
# the machine that builds has them, since the README builds where it runs (the pair loop
# takes about 10 % less time, bench/RESULTS.md); 'avx2' forces them; 'baseline' is the
# compiler's default x86-64, for a binary that must run on older CPUs too (a package, a
# cluster's oldest nodes). Every target alike, never the core alone: Eigen aligns its
# fixed-size types to 32 bytes under AVX and to 16 without, and an Eigen object passed
# across two libraries built apart is then misaligned on one side (UBSan reports it).
set(LIQSPH_ISA "auto" CACHE STRING "Instruction set of every target: auto, avx2 or baseline")
set_property(CACHE LIQSPH_ISA PROPERTY STRINGS auto avx2 baseline)
set(LIQSPH_ISA_FLAGS "")
if(NOT LIQSPH_ISA MATCHES "^(auto|avx2|baseline)$")
  message(FATAL_ERROR "LIQSPH_ISA is '${LIQSPH_ISA}': it takes auto, avx2 or baseline")
endif()
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  if(LIQSPH_ISA STREQUAL "auto")
    include(CheckCXXSourceRuns)
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                          LIQSPH_HOST_HAS_AVX2_FMA)
    if(LIQSPH_HOST_HAS_AVX2_FMA)
      set(LIQSPH_ISA_FLAGS -mavx2 -mfma)
    endif()
  elseif(LIQSPH_ISA STREQUAL "avx2")
    set(LIQSPH_ISA_FLAGS -mavx2 -mfma)
  endif()
endif()
add_compile_options(${LIQSPH_ISA_FLAGS})
message(STATUS "liqsph: instruction set ${LIQSPH_ISA}: '${LIQSPH_ISA_FLAGS}'")

add_subdirectory(core)
foreach(dir api server clients)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
