# Interop: files written by mwd::mcap, read by an independent implementation (@mcap/core, the
# reference TypeScript library, under Node.js). The npm packages are pinned by package-lock.json
# and installed into the build directory by a fixture test; a missing node/npm or an unreachable
# registry fails the test with a message, never skips it.
add_executable(mcap_write_sample_files write_sample_files.cpp)
target_link_libraries(mcap_write_sample_files PRIVATE mwd::mcap mwd_warnings)
set_target_properties(mcap_write_sample_files PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

set(MWD_MCAP_INTEROP_DIR ${PROJECT_BINARY_DIR}/interop/mcap)
find_program(MWD_NODE_EXECUTABLE node)

add_test(NAME mcap_interop_install
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_CURRENT_SOURCE_DIR} ${MWD_MCAP_INTEROP_DIR})
set_tests_properties(mcap_interop_install PROPERTIES
  FIXTURES_SETUP mcap_interop_npm LABELS interop TIMEOUT 300)

add_test(NAME mcap_interop_write_files
  COMMAND mcap_write_sample_files ${MWD_MCAP_INTEROP_DIR}/files)
set_tests_properties(mcap_interop_write_files PROPERTIES
  FIXTURES_SETUP mcap_interop_files LABELS interop)

if(MWD_NODE_EXECUTABLE)
  add_test(NAME mcap_interop_check_with_mcap_core
    COMMAND ${MWD_NODE_EXECUTABLE} ${MWD_MCAP_INTEROP_DIR}/check_with_mcap_core.mjs
            ${MWD_MCAP_INTEROP_DIR}/files)
else()
  add_test(NAME mcap_interop_check_with_mcap_core
    COMMAND sh -c "echo 'mcap interop: node not found when configuring; install Node.js 20 and re-run cmake' >&2; exit 1")
endif()
set_tests_properties(mcap_interop_check_with_mcap_core PROPERTIES
  FIXTURES_REQUIRED "mcap_interop_npm;mcap_interop_files" LABELS interop TIMEOUT 300)
