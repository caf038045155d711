# Benchmarks: not tests. Run them by hand (see bench/RESULTS.md for the commands).

# liqsph_solver_bench(NAME SOURCE): a benchmark that links the solver and finds cases/.
function(liqsph_solver_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE liqsph_core liqsph_api)
  target_compile_definitions(${name} PRIVATE LIQSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

liqsph_solver_bench(bench_dam_break_throughput dam_break_throughput.cpp)
liqsph_solver_bench(bench_poiseuille_convergence poiseuille_convergence.cpp)
# issue 9: implicit viscosity, arrest, rigid plugs, delta-SPH, shifting
liqsph_solver_bench(bench_bingham_plug bingham_plug.cpp)
liqsph_solver_bench(bench_slump_arrest slump_arrest.cpp)
liqsph_solver_bench(bench_recovery_large_dt recovery_large_dt.cpp)
liqsph_solver_bench(bench_taylor_green taylor_green.cpp)
liqsph_solver_bench(bench_dam_break_noise dam_break_noise.cpp)
liqsph_solver_bench(bench_still_water_rest still_water_rest.cpp)
liqsph_solver_bench(bench_lattice_stability lattice_stability.cpp)
# issue 11: the ETA against the time in fact left, on every shipped case
liqsph_solver_bench(bench_eta_accuracy eta_accuracy.cpp)
target_link_libraries(bench_eta_accuracy PRIVATE liqsph_io)

find_package(Threads REQUIRED)
if(TARGET liqsphd)
  add_executable(bench_service_load service_load.cpp)
  target_include_directories(bench_service_load PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_service_load PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

  # issue 14: the queue of record's event insert rate (deploy/SCALING.md)
  add_executable(bench_event_insert_rate event_insert_rate.cpp)
  target_link_libraries(bench_event_insert_rate PRIVATE liqsphd_lib Threads::Threads)

  add_executable(bench_stalled_streams stalled_streams.cpp)
  target_include_directories(bench_stalled_streams PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_stalled_streams PRIVATE nlohmann_json::nlohmann_json)
endif()

# issue 11: OpenMP wait policy on a loaded machine
liqsph_solver_bench(bench_omp_wait_policy omp_wait_policy.cpp)

# issue 15: against DualSPHysics on its own dam break (its binary only where an operator supplies it)
liqsph_solver_bench(bench_dualsphysics_dam_break dualsphysics_dam_break.cpp)
