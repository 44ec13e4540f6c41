mwd_add_unit_test(test_common
  SOURCES
    test_csv.cpp
    test_calibration_file.cpp
    test_calibration_json.cpp
  LIBS mwd::common)
