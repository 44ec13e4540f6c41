# The service skeleton (command line, config then flags, bus section, exit status) and the
# escaping of peer text.
mwd_add_unit_test(test_service
  SOURCES test_service_app.cpp test_bus_options.cpp test_peer_text.cpp test_fastdds_log.cpp
          test_log_repeats.cpp
  LIBS mwd::service_bus fastrtps CLI11::CLI11 mwd_version)
target_compile_definitions(test_service PRIVATE
  MWD_QOS_TEST_FILE="${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_test_loopback.xml")
