# mwd-dashboard: its logic without sockets (unit), and with the rig as real processes, Foxglove's
# client library under Node and Debian's Chromium (puppeteer-core). The npm packages are pinned
# by package-lock.json and installed into the build directory by a fixture test; a missing
# node, npm or chromium fails the tests with a message, never skips them.
if(NOT TARGET mwd-dashboard)
  return()
endif()

mwd_add_unit_test(test_dashboard
  SOURCES test_dashboard_model.cpp test_foxglove_protocol.cpp
  LIBS mwd::dashboard_lib
  LABEL dashboard)

set(MWD_DASHBOARD_NODE_DIR ${PROJECT_BINARY_DIR}/tests/dashboard-node)
find_program(MWD_NODE_EXECUTABLE node)
if(NOT MWD_NODE_EXECUTABLE)
  set(MWD_NODE_EXECUTABLE /usr/bin/node)
endif()

add_test(NAME dashboard_npm_install
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_CURRENT_SOURCE_DIR} ${MWD_DASHBOARD_NODE_DIR})
set_tests_properties(dashboard_npm_install PROPERTIES
  FIXTURES_SETUP dashboard_npm LABELS dashboard TIMEOUT 300)

add_executable(test_dashboard_rig test_dashboard_rig.cpp)
target_link_libraries(test_dashboard_rig PRIVATE mwd::core mwd::common mwd::log_store
  mwd::transport mwd::test_support nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
  mwd_warnings)
target_compile_definitions(test_dashboard_rig PRIVATE
  MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MWD_DASHBOARD_NODE_DIR="${MWD_DASHBOARD_NODE_DIR}" MWD_NODE_EXECUTABLE="${MWD_NODE_EXECUTABLE}")
set_target_properties(test_dashboard_rig PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(test_dashboard_rig mwd-acquisition mwd-solver mwd-gateway mwd-rig-depth mwd-dashboard)
gtest_discover_tests(test_dashboard_rig DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS dashboard FIXTURES_REQUIRED dashboard_npm TIMEOUT 300)
