# mwd-calibrate: its library without a bus (unit), and the real executable on CSV input and
# through stdin pipes (unit: no network, no terminal).
mwd_add_unit_test(test_calibrate
  SOURCES test_calibrate_parts.cpp test_calibrate_run.cpp
  LIBS mwd::calibrate_lib mwd::common mwd::runtime mwd::transport nlohmann_json::nlohmann_json)

mwd_add_unit_test(test_calibrate_cli
  SOURCES test_mwd_calibrate_cli.cpp
  LIBS mwd::core mwd::common nlohmann_json::nlohmann_json)
target_compile_definitions(test_calibrate_cli PRIVATE MWD_CALIBRATE_BIN="$<TARGET_FILE:mwd-calibrate>")
add_dependencies(test_calibrate_cli mwd-calibrate)

# On a real Fast DDS bus (its own domain ids 61-63, loopback profile).
mwd_add_unit_test(test_calibrate_bus
  SOURCES test_calibrate_bus.cpp
  LIBS mwd::core mwd::common mwd::transport_fastdds
  LABEL integration)
target_compile_definitions(test_calibrate_bus PRIVATE
  MWD_CALIBRATE_BIN="$<TARGET_FILE:mwd-calibrate>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_calibrate_bus mwd-calibrate)
