liqsph_test(api_tests LABEL unit
  SOURCES test_parse_valid.cpp test_bad_cases.cpp test_schema_text.cpp test_rheology_mapping.cpp
  LIBS liqsph_api)
