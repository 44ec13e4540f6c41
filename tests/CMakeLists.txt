include(GoogleTest)

# mwd_add_unit_test(<name> SOURCES <files...> LIBS <targets...> [LABEL unit|integration])
function(mwd_add_unit_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mwd_warnings)
  target_compile_definitions(${name} PRIVATE
    MWD_REFS_DIR="${MWD_REFS_DIR}" MWD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

# Public reference data sit beside the repository (shared/refs/mwd); a copy may be named.
set(MWD_REFS_DIR "${PROJECT_SOURCE_DIR}/../shared/refs/mwd" CACHE PATH "Public MWD reference data")

add_subdirectory(unit/core)
if(MWD_BUILD_TOOLS)
  add_subdirectory(unit/common)
  add_subdirectory(cli)
endif()
