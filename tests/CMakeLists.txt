include(GoogleTest)

# mwd_add_unit_test(<name> SOURCES <files...> LIBS <targets...> [LABEL unit|integration]
#                   [FIXTURE <ctest fixture its tests require>] [TIMEOUT <seconds per test>]);
# every test links mwd::test_support (tests/support).
# EXECUTABLES: the project's programs the test starts: built before it, found in MWD_BIN_DIR
# (their directory), with the checkout in MWD_SOURCE_DIR.
function(mwd_add_unit_test name)
  cmake_parse_arguments(ARG "" "LABEL;FIXTURE;TIMEOUT" "SOURCES;LIBS;EXECUTABLES" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} mwd::test_support GTest::gtest GTest::gtest_main
    mwd_warnings)
  target_compile_definitions(${name} PRIVATE
    MWD_REFS_DIR="${MWD_REFS_DIR}" MWD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(ARG_EXECUTABLES)
    list(GET ARG_EXECUTABLES 0 _first)
    target_compile_definitions(${name} PRIVATE
      MWD_BIN_DIR="$<TARGET_FILE_DIR:${_first}>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} ${ARG_EXECUTABLES})
  endif()
  set(_properties)
  if(ARG_FIXTURE)
    list(APPEND _properties FIXTURES_REQUIRED ${ARG_FIXTURE})
  endif()
  if(ARG_TIMEOUT)
    list(APPEND _properties TIMEOUT ${ARG_TIMEOUT})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} ${_properties} DISCOVERY_TIMEOUT 60)
endfunction()

# Public reference data (a copy with its provenance in tests/data/refs/README.md).
set(MWD_REFS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data/refs" CACHE PATH "Public MWD reference data")

# The dependency rule: base and core include nothing but themselves, Eigen and std.
add_test(NAME check_core_includes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_core_includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(check_core_includes PROPERTIES LABELS unit)

add_subdirectory(support)
add_subdirectory(unit/core)
if(MWD_CORE_ONLY)
  return()
endif()
add_subdirectory(unit/can)
add_subdirectory(unit/mcap)
add_subdirectory(unit/wits)
add_subdirectory(unit/survey)
add_subdirectory(interop/mcap)
if(MWD_BUILD_TOOLS)
  add_subdirectory(unit/common)
  add_subdirectory(cli)
endif()
if(MWD_BUILD_SERVICES)
  add_subdirectory(unit/serial)
  add_subdirectory(unit/log_store)
  add_subdirectory(unit/gateway)
  add_subdirectory(unit/drivers)
  add_subdirectory(unit/scenario)
  add_subdirectory(unit/acquisition)
  add_subdirectory(unit/solver)
  add_subdirectory(unit/can_bridge)
  add_subdirectory(unit/depth)
  if(MWD_WITH_FASTDDS)
    add_subdirectory(unit/calibrate)
    add_subdirectory(unit/transport)
    add_subdirectory(unit/service)
    add_subdirectory(unit/config)
    add_subdirectory(integration)
    add_subdirectory(hosts)
    add_subdirectory(recording)
    add_subdirectory(chaos)
    add_subdirectory(dashboard)
    add_subdirectory(security)
  endif()
endif()
