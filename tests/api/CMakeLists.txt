liqsph_test(api_tests LABEL unit
  SOURCES test_parse_valid.cpp test_bad_cases.cpp test_schema_text.cpp test_rheology_mapping.cpp
          test_input_bounds.cpp test_fuzz_findings.cpp test_list_and_name_checks.cpp test_viscosity_solver.cpp test_initial_settling.cpp
          test_dsph_options.cpp test_study_spec.cpp test_advisories.cpp test_study_plots.cpp test_estimate_json.cpp test_case_request.cpp test_result_plots.cpp test_site_inputs.cpp test_base_shaking.cpp test_wall_treatments.cpp test_schema_defaults.cpp
  LIBS liqsph_api)

# The service's submission caps (server/admission.cpp): pure functions of a parsed case.
liqsph_test(api_admission_test LABEL unit
  SOURCES test_admission.cpp
  LIBS liqsphd_lib)
