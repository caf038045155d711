# Checkpoints and resumed runs (core/sim/CHECKPOINTS.md).
liqsph_test(sim_checkpoint_file_test LABEL unit
  SOURCES checkpoint_file_test.cpp
  LIBS liqsph_core liqsph_api)

liqsph_test(sim_resume_test LABEL unit
  SOURCES resume_test.cpp
  LIBS liqsph_io liqsph_core liqsph_api)

# Issue 8: no non-finite value reaches a result; cancellation in set-up and outputs.
liqsph_test(sim_bounds_test LABEL unit
  SOURCES bounds_test.cpp
  LIBS liqsph_core liqsph_api)

# Issue 11: the ETA at the run's recent pace (core/sim/eta.hpp).
liqsph_test(sim_eta_test LABEL unit
  SOURCES eta_test.cpp
  LIBS liqsph_core)

# Issue 15: the symmetric pair loop against the loop over every pair it replaced.
liqsph_test(sim_pair_symmetry_test LABEL unit
  SOURCES pair_symmetry_test.cpp
  LIBS liqsph_core liqsph_api)

# Issue 15: the pair loop in SIMD lanes over cluster pairs against the loop over every pair.
liqsph_test(sim_cluster_pair_test LABEL unit
  SOURCES cluster_pair_test.cpp
  LIBS liqsph_core liqsph_api)

# Issue 15: the strain-rate pass that takes each pair once against the gather it replaced.
liqsph_test(sim_strain_symmetry_test LABEL unit
  SOURCES strain_symmetry_test.cpp
  LIBS liqsph_core liqsph_api)

# Issue 15: the kick and the monitors in one parallel region on a team.
liqsph_test(sim_shared_region_test LABEL unit
  SOURCES shared_region_test.cpp
  LIBS liqsph_core liqsph_api)

# Issue 15: the cluster loops' pair lists kept across steps within a skin.
liqsph_test(sim_pair_list_epoch_test LABEL unit
  SOURCES pair_list_epoch_test.cpp
  LIBS liqsph_core liqsph_api)

# A fixed step lands on the snapshot times: the time is the steps' compensated sum.
liqsph_test(sim_time_sum_test LABEL unit
  SOURCES time_sum_test.cpp
  LIBS liqsph_core liqsph_api)
