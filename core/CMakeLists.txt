# liqsph_core: the SPH engine. Knows nothing of HTTP, SQLite or JSON.
# The pluggable folders are globbed, so that a new rheology model or wall treatment is its
# file and its line in core/rheology/models.def or core/boundary/treatments.def
# (CONTRIBUTING.md), with no build edit; CONFIGURE_DEPENDS makes a new file re-run CMake.
file(GLOB LIQSPH_PLUGGABLE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/rheology/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/boundary/*.cpp)
add_library(liqsph_core STATIC
  ${LIQSPH_PLUGGABLE_SOURCES}
  scene/fill.cpp
  scene/hydrostatic.cpp
  scene/initial_fields.cpp
  physics/pair_forces_quintic.cpp
  physics/pair_forces_cubic.cpp
  physics/pair_forces_wendland.cpp
  physics/pair_forces_gaussian.cpp
  physics/pair_forces_registry.cpp
  physics/cluster_pairs.cpp
  physics/pre_pass.cpp
  physics/implicit_viscosity.cpp
  physics/particle_shifting.cpp
  physics/base_shaking.cpp
  params/parameter_block.cpp
  sim/simulation_setup.cpp
  sim/simulation_step.cpp
  sim/settling.cpp
  sim/probes.cpp
  sim/probe_types.cpp
  sim/simulation_state.cpp
  sim/checkpoint.cpp
  sim/checkpoint_reader.cpp
  sim/run.cpp
  sim/output_schedule.cpp
  sim/simulation_walls.cpp
  sim/body_force.cpp
  sim/finite_guard.cpp
  sim/openmp_runtime.cpp
  studies/convergence.cpp
  studies/quantity.cpp
  studies/reference_errors.cpp
  studies/sloshing_reference.cpp
  studies/scene_estimate.cpp
  studies/cost_model.cpp
  estimators/lateral_spread.cpp
)
target_include_directories(liqsph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(liqsph_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE PkgConfig::MUPARSER)
target_compile_options(liqsph_core PRIVATE $<$<CONFIG:Release>:-O3>)
# No code here reads errno after a math call: without it sqrt is one instruction in the
# pair loop instead of a call guarded by a branch (issue 15).
target_compile_options(liqsph_core PRIVATE -fno-math-errno)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
