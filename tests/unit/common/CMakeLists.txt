mwd_add_unit_test(test_common
  SOURCES
    test_csv.cpp
    test_calibration_file.cpp
    test_calibration_json.cpp
    test_error_model_file.cpp
    test_geomagnetic_model.cpp
    test_site_reference.cpp
  LIBS mwd::common)
target_compile_definitions(test_common PRIVATE MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MWD_ERROR_MODELS_FILE="${PROJECT_SOURCE_DIR}/deploy/iscwsa/model_terms.csv")

# GeographicLib evaluates the same coefficients independently (Debian libgeographiclib-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
mwd_add_unit_test(test_geomagnetic_model_geographiclib
  SOURCES test_geomagnetic_model_geographiclib.cpp
  LIBS mwd::common PkgConfig::GEOGRAPHICLIB)
