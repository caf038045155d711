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
# GCC notes, where a function passes a vector wider than the build's registers, that the
# ABI for it changed in GCC 4.6; the cluster pair loop's 8-lane vectors in a build without
# AVX-512 are such (core/physics/simd_lanes.hpp), inline and never across libraries.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-psabi)
endif()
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

# The instruction set of every target (issue 15). 'auto', the default: the widest of AVX-512,
# AVX2 with FMA, or neither that the machine that builds has, since the README builds where
# it runs. AVX2 takes about 10 % off the scalar pair loop; AVX-512 lets the cluster pair loop
# take two particles at once in 8 lanes (core/physics/simd_lanes.hpp, bench/RESULTS.md),
# while the compiler's own vectorisation keeps to 256 bits (-mprefer-vector-width), as with
# AVX2. 'auto' takes AVX-512 only where the CPU also has VBMI2 (Intel Ice Lake and later, AMD
# Zen 4 and later): the generation before it (Skylake-SP, Cascade Lake) lowers its clock
# for 512-bit arithmetic, and often has one 512-bit FMA unit, so AVX2 is the faster there.
# 'avx512' and 'avx2' force theirs; 'baseline' is the compiler's default x86-64, for a binary
# that must run on older CPUs too (a package, a cluster's oldest nodes). Every target alike,
# never the core alone: Eigen aligns its fixed-size types to the vector width, and an Eigen
# object passed across two libraries built apart is then misaligned on one side (UBSan
# reports it).
set(LIQSPH_ISA "auto" CACHE STRING "Instruction set of every target: auto, avx512, avx2 or baseline")
set_property(CACHE LIQSPH_ISA PROPERTY STRINGS auto avx512 avx2 baseline)
set(LIQSPH_ISA_FLAGS "")
if(NOT LIQSPH_ISA MATCHES "^(auto|avx512|avx2|baseline)$")
  message(FATAL_ERROR "LIQSPH_ISA is '${LIQSPH_ISA}': it takes auto, avx512, avx2 or baseline")
endif()
set(liqsph_avx2_flags -mavx2 -mfma)
set(liqsph_avx512_flags -mavx2 -mfma -mavx512f -mavx512dq -mavx512vl -mprefer-vector-width=256)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  if(LIQSPH_ISA STREQUAL "auto")
    include(CheckCXXSourceRuns)
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                          LIQSPH_HOST_HAS_AVX2_FMA)
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512dq\") && __builtin_cpu_supports(\"avx512vl\") && __builtin_cpu_supports(\"avx512vbmi2\") ? 0 : 1; }"
                          LIQSPH_HOST_HAS_AVX512_VBMI2)
    if(LIQSPH_HOST_HAS_AVX2_FMA AND LIQSPH_HOST_HAS_AVX512_VBMI2)
      set(LIQSPH_ISA_FLAGS ${liqsph_avx512_flags})
    elseif(LIQSPH_HOST_HAS_AVX2_FMA)
      set(LIQSPH_ISA_FLAGS ${liqsph_avx2_flags})
    endif()
  elseif(LIQSPH_ISA STREQUAL "avx512")
    set(LIQSPH_ISA_FLAGS ${liqsph_avx512_flags})
  elseif(LIQSPH_ISA STREQUAL "avx2")
    set(LIQSPH_ISA_FLAGS ${liqsph_avx2_flags})
  endif()
endif()
add_compile_options(${LIQSPH_ISA_FLAGS})
if("-mavx512f" IN_LIST LIQSPH_ISA_FLAGS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options("SHELL:-include ${CMAKE_CURRENT_SOURCE_DIR}/core/avx512_intrinsics_prelude.hpp")
endif()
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
