liqsph_test(validation_poiseuille LABEL validation
  SOURCES poiseuille_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_dam_break LABEL validation
  SOURCES dam_break_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_3d LABEL validation
  SOURCES three_d_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(unit_pipeline LABEL unit
  SOURCES pipeline_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_bingham_poiseuille LABEL validation
  SOURCES bingham_poiseuille_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_stability LABEL validation
  SOURCES stability_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_gravity_flow LABEL validation
  SOURCES gravity_flow_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_implicit_viscosity LABEL validation
  SOURCES implicit_viscosity_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_slump_arrest LABEL validation
  SOURCES slump_arrest_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_density_diffusion LABEL validation
  SOURCES density_diffusion_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_vortex LABEL validation
  SOURCES vortex_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_xsph_form LABEL validation
  SOURCES xsph_form_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_hamada_viscous LABEL validation
  SOURCES hamada_viscous_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_hamada_bingham LABEL validation
  SOURCES hamada_bingham_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(unit_effective_stress LABEL unit
  SOURCES effective_stress_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_force_probe LABEL validation
  SOURCES force_probe_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(unit_shifting LABEL unit
  SOURCES shifting_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_rest LABEL validation
  SOURCES rest_test.cpp LIBS liqsph_core liqsph_api)
liqsph_test(validation_long_rest LABEL validation
  SOURCES long_rest_test.cpp LIBS liqsph_core liqsph_api)
# issue 10: the shipped Poiseuille study through `liqsph study` (about 10 s on one core)
liqsph_test(validation_study_poiseuille LABEL validation
  SOURCES study_poiseuille_test.cpp LIBS liqsph_cli_lib liqsph_api liqsph_io liqsph_core)

liqsph_test(validation_study_references LABEL validation
  SOURCES study_references_test.cpp LIBS liqsph_cli_lib liqsph_api liqsph_io liqsph_core)

# issue 13 §2: base shaking against linear sloshing theory (cases/sloshing-tank.json)
liqsph_test(validation_shaking LABEL validation
  SOURCES shaking_test.cpp LIBS liqsph_core liqsph_api)
