# Writes the ctest file with one test per case of the VM cases binary: vm.<Suite>.<Case>, each
# requiring the vm.boot fixture, plus vm.all_cases_reported. Run with cmake -P after each link:
#   -DTESTS_BIN=<mwd_vm_tests> -DOUTPUT=<file.cmake> -DOUT_DIR=<run-vm.sh output dir>
#   -DCHECK_SCRIPT=<check-result.sh>
execute_process(COMMAND "${TESTS_BIN}" --gtest_list_tests
  OUTPUT_VARIABLE listing RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${TESTS_BIN} --gtest_list_tests failed (${status}): ${errors}")
endif()

set(cases "")
set(suite "")
string(REPLACE "\n" ";" lines "${listing}")
foreach(line IN LISTS lines)
  string(REGEX REPLACE "#.*$" "" line "${line}")  # type and value parameter comments
  string(STRIP "${line}" name)
  if(name STREQUAL "")
    continue()
  endif()
  if(line MATCHES "^[^ ]")
    # "Suite." (or "Prefix/Suite/0."); other lines, such as gtest_main's banner, are no suite.
    if(name MATCHES "^[A-Za-z0-9_/]+\\.$")
      set(suite "${name}")
    else()
      set(suite "")
    endif()
  elseif(NOT suite STREQUAL "" AND NOT suite MATCHES "^DISABLED_" AND NOT name MATCHES "^DISABLED_")
    list(APPEND cases "${suite}${name}")
  endif()
endforeach()
list(LENGTH cases count)
if(count EQUAL 0)
  message(FATAL_ERROR "${TESTS_BIN} lists no cases")
endif()

set(text "# Generated from ${TESTS_BIN} --gtest_list_tests; do not edit.\n")
foreach(case IN LISTS cases)
  string(APPEND text "add_test(vm.${case} bash \"${CHECK_SCRIPT}\" case \"${OUT_DIR}\" ${case})\n")
  string(APPEND text "set_tests_properties(vm.${case} PROPERTIES FIXTURES_REQUIRED mwd_vm LABELS vm)\n")
endforeach()
string(APPEND text "add_test(vm.all_cases_reported bash \"${CHECK_SCRIPT}\" count \"${OUT_DIR}\" ${count})\n")
string(APPEND text "set_tests_properties(vm.all_cases_reported PROPERTIES FIXTURES_REQUIRED mwd_vm LABELS vm)\n")
file(WRITE "${OUTPUT}.tmp" "${text}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
