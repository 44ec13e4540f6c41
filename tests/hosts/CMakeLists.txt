# The rig over several hosts on one machine (network namespaces, tests/hosts/netns.sh): needs root
# and iproute2, as CI has; a machine without them fails these tests with the reason (label hosts).
add_executable(test_hosts test_hosts.cpp test_hosts_links.cpp test_hosts_faults.cpp)
target_link_libraries(test_hosts PRIVATE mwd::core mwd::common mwd::log_store mwd::test_support
  GTest::gtest GTest::gtest_main mwd_warnings)
target_compile_definitions(test_hosts PRIVATE
  MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(test_hosts PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(test_hosts mwd-acquisition mwd-solver mwd-gateway mwd-monitor mwd-log)
# The fault tests run up to ~40 s each; a 10 s cut at 100 Hz needs its 22 s of samples.
gtest_discover_tests(test_hosts PROPERTIES LABELS hosts TIMEOUT 180 DISCOVERY_TIMEOUT 60)

# A 60 s cut of the gateway's host: a test of its own for its longer timeout.
add_executable(test_hosts_long test_hosts_long_cut.cpp)
target_link_libraries(test_hosts_long PRIVATE mwd::core mwd::common mwd::log_store mwd::test_support
  GTest::gtest GTest::gtest_main mwd_warnings)
target_compile_definitions(test_hosts_long PRIVATE
  MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(test_hosts_long PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(test_hosts_long mwd-acquisition mwd-solver mwd-gateway mwd-log)
gtest_discover_tests(test_hosts_long PROPERTIES LABELS hosts TIMEOUT 300 DISCOVERY_TIMEOUT 60)

# The latency benchmark across hosts (bench/latency/across-hosts.sh), a 2 s smoke run of one tool.
if(MWD_BUILD_BENCHMARKS)
  add_executable(test_hosts_bench test_hosts_bench.cpp)
  target_link_libraries(test_hosts_bench PRIVATE mwd::core mwd::common mwd::log_store
    mwd::test_support nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main mwd_warnings)
  target_compile_definitions(test_hosts_bench PRIVATE
    MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(test_hosts_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_dependencies(test_hosts_bench mwd-pipeline-latency)
  gtest_discover_tests(test_hosts_bench PROPERTIES LABELS hosts TIMEOUT 180 DISCOVERY_TIMEOUT 60)
endif()
