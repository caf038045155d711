# Unit tests of the SPH core: one executable per concept.
liqsph_test(core_kernels_test LABEL unit
  SOURCES kernels_test.cpp
  LIBS liqsph_core)

liqsph_test(core_neighbour_search_test LABEL unit
  SOURCES neighbour_search_test.cpp
  LIBS liqsph_core)

liqsph_test(core_fill_test LABEL unit
  SOURCES fill_test.cpp
  LIBS liqsph_core)

liqsph_test(core_monitors_test LABEL unit
  SOURCES monitors_test.cpp
  LIBS liqsph_core)

liqsph_test(core_parameter_block_test LABEL unit
  SOURCES parameter_block_test.cpp
  LIBS liqsph_core)

liqsph_test(core_rheology_test LABEL unit
  SOURCES rheology_test.cpp
  LIBS liqsph_core)

liqsph_test(core_lattice_stability_test LABEL unit
  SOURCES lattice_stability_test.cpp
  LIBS liqsph_core)

liqsph_test(core_convergence_test LABEL unit
  SOURCES convergence_test.cpp
  LIBS liqsph_core)

liqsph_test(core_reference_errors_test LABEL unit
  SOURCES reference_errors_test.cpp
  LIBS liqsph_core)

liqsph_test(core_estimators_test LABEL unit
  SOURCES estimators_test.cpp
  LIBS liqsph_core)

liqsph_test(core_base_shaking_test LABEL unit
  SOURCES base_shaking_test.cpp
  LIBS liqsph_core)
