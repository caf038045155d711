# Checkpoints and resumed runs (core/sim/CHECKPOINTS.md).
liqsph_test(sim_checkpoint_file_test LABEL unit
  SOURCES checkpoint_file_test.cpp
  LIBS liqsph_core liqsph_api)

liqsph_test(sim_resume_test LABEL unit
  SOURCES resume_test.cpp
  LIBS liqsph_io liqsph_core liqsph_api)
