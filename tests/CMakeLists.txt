include(GoogleTest)

# mwd_add_unit_test(<name> SOURCES <files...> LIBS <targets...> [LABEL unit|integration]
#                   [FIXTURE <ctest fixture its tests require>]);
# every test links mwd::test_support (tests/support).
function(mwd_add_unit_test name)
  cmake_parse_arguments(ARG "" "LABEL;FIXTURE" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} mwd::test_support GTest::gtest GTest::gtest_main
    mwd_warnings)
  target_compile_definitions(${name} PRIVATE
    MWD_REFS_DIR="${MWD_REFS_DIR}" MWD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  set(_fixture)
  if(ARG_FIXTURE)
    set(_fixture FIXTURES_REQUIRED ${ARG_FIXTURE})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} ${_fixture} DISCOVERY_TIMEOUT 60)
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
    add_subdirectory(recording)
    add_subdirectory(dashboard)
    add_subdirectory(security)
  endif()
endif()
