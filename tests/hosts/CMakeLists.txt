# The rig over several hosts on one machine (network namespaces, tests/hosts/netns.sh): needs root
# and iproute2, as CI has; a machine without them fails these tests with the reason (label hosts).
add_executable(test_hosts test_hosts.cpp test_hosts_links.cpp)
target_link_libraries(test_hosts PRIVATE mwd::core mwd::common mwd::log_store mwd::test_support
  GTest::gtest GTest::gtest_main mwd_warnings)
target_compile_definitions(test_hosts PRIVATE
  MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(test_hosts PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(test_hosts mwd-acquisition mwd-solver mwd-gateway mwd-monitor mwd-log)
gtest_discover_tests(test_hosts PROPERTIES LABELS hosts TIMEOUT 120 DISCOVERY_TIMEOUT 60)
