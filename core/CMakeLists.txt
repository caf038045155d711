# liqsph_core: the SPH engine. Knows nothing of HTTP, SQLite or JSON.
add_library(liqsph_core STATIC
  scene/fill.cpp
  scene/hydrostatic.cpp
  scene/initial_fields.cpp
  physics/pair_forces_quintic.cpp
  physics/pair_forces_cubic.cpp
  physics/pair_forces_wendland.cpp
  physics/pair_forces_gaussian.cpp
  physics/pair_forces_registry.cpp
  physics/pre_pass.cpp
  physics/implicit_viscosity.cpp
  physics/particle_shifting.cpp
  boundary/lennard_jones.cpp
  boundary/adami.cpp
  boundary/generalized_adami.cpp
  boundary/mdbc.cpp
  boundary/mirrored_velocity.cpp
  boundary/registry.cpp
  physics/base_shaking.cpp
  rheology/registry.cpp
  rheology/newtonian.cpp
  rheology/bingham.cpp
  rheology/pseudo_plastic.cpp
  rheology/rheology_pass.cpp
  sim/simulation_setup.cpp
  sim/simulation_step.cpp
  sim/settling.cpp
  sim/probes.cpp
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
  rheology/residual_strength.cpp
)
target_include_directories(liqsph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(liqsph_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE PkgConfig::MUPARSER)
target_compile_options(liqsph_core PRIVATE $<$<CONFIG:Release>:-O3>)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
