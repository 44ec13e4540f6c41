mwd_add_unit_test(test_common
  SOURCES
    test_csv.cpp
    test_calibration_file.cpp
    test_calibration_json.cpp
    test_error_model_file.cpp
  LIBS mwd::common)
target_compile_definitions(test_common PRIVATE
  MWD_ERROR_MODELS_FILE="${PROJECT_SOURCE_DIR}/deploy/iscwsa/model_terms.csv")
