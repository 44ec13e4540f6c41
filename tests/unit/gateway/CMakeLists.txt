mwd_add_unit_test(test_gateway_logic SOURCES test_gateway_logic.cpp LIBS mwd::gateway LABEL unit)
target_compile_definitions(test_gateway_logic PRIVATE MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mwd_add_unit_test(test_gateway_service SOURCES test_gateway_service.cpp test_gateway_service_line.cpp
  LIBS mwd::gateway mwd::serial_test_support LABEL integration)

# The line's tools as real processes on real ptys.
mwd_add_unit_test(test_mwd_monitor SOURCES test_mwd_monitor.cpp
  LIBS mwd::core mwd::gateway mwd::serial_test_support LABEL integration)
target_compile_definitions(test_mwd_monitor PRIVATE MWD_MONITOR_BIN="$<TARGET_FILE:mwd-monitor>")
add_dependencies(test_mwd_monitor mwd-monitor)

if(MWD_WITH_FASTDDS)
  mwd_add_unit_test(test_mwd_gateway SOURCES test_mwd_gateway.cpp test_mwd_gateway_log_store.cpp
    LIBS mwd::core mwd::log_store mwd::transport_fastdds mwd::serial_test_support
      SQLite::SQLite3
    LABEL integration)
  target_compile_definitions(test_mwd_gateway PRIVATE
    MWD_GATEWAY_BIN="$<TARGET_FILE:mwd-gateway>"
    MWD_QOS_TEST_FILE="${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_test_loopback.xml")
  add_dependencies(test_mwd_gateway mwd-gateway)
endif()

# WITS level 0 output: the records, the heartbeat, the item map, a TCP client and a pty.
mwd_add_unit_test(test_wits_output SOURCES test_wits_output.cpp LIBS mwd::gateway LABEL unit)
target_link_libraries(test_wits_output PRIVATE util)
# When the gateway reads the solver's kept attitude history (history_catch_up.hpp).
mwd_add_unit_test(test_history_catch_up SOURCES test_history_catch_up.cpp LIBS mwd::gateway
  LABEL unit)
