# SocketCAN tests on a real Linux CAN stack: run-vm.sh boots Debian's kernel in QEMU with vcan0
# and runs mwd_vm_tests inside it; ctest reports each case as its own test (vm.<Suite>.<Case>).
# See README.md, including how to add a case.

# The cases. They run only inside the VM, so the binary is not a host ctest test itself.
add_executable(mwd_vm_tests
  cases/test_guest_setup.cpp
  cases/test_kernel_can.cpp
  cases/test_can_utils.cpp
  cases/test_can_bridge.cpp
  cases/test_can_rig.cpp
)
target_include_directories(mwd_vm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cases)
target_link_libraries(mwd_vm_tests PRIVATE mwd::test_support GTest::gtest GTest::gtest_main mwd_version mwd_warnings
  mwd::can_bridge mwd::socketcan mwd::transport_fastdds mwd::log_store mwd::common)

# The service executables go into the guest with the cases: building the cases builds them, and
# a case checks that each one runs there.
set(MWD_VM_SERVICE_TARGETS mwd-acquisition mwd-solver mwd-gateway mwd-monitor mwd-can-bridge)
set(MWD_VM_EXPECTED_BINARIES "")
foreach(service IN LISTS MWD_VM_SERVICE_TARGETS)
  if(TARGET ${service})
    add_dependencies(mwd_vm_tests ${service})
    list(APPEND MWD_VM_EXPECTED_BINARIES ${service})
  endif()
endforeach()
string(REPLACE ";" "," MWD_VM_EXPECTED_BINARIES "${MWD_VM_EXPECTED_BINARIES}")
target_compile_definitions(mwd_vm_tests PRIVATE
  MWD_VM_EXPECTED_BINARIES="${MWD_VM_EXPECTED_BINARIES}")
set_target_properties(mwd_vm_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_executable(mwd::vm_tests ALIAS mwd_vm_tests)

set(MWD_VM_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/out)
set(MWD_VM_CASES_FILE ${CMAKE_CURRENT_BINARY_DIR}/vm_cases.cmake)

# The case list comes from the binary itself (--gtest_list_tests runs on the host: it is a normal
# x86-64 executable), regenerated after every link, so a new TEST_F needs no CMake change.
add_custom_command(TARGET mwd_vm_tests POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DTESTS_BIN=$<TARGET_FILE:mwd_vm_tests>
          -DOUTPUT=${MWD_VM_CASES_FILE} -DOUT_DIR=${MWD_VM_OUT_DIR}
          -DCHECK_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/check-result.sh
          -P ${CMAKE_CURRENT_SOURCE_DIR}/discover_cases.cmake
  COMMENT "Listing the VM cases of mwd_vm_tests"
  VERBATIM)

# Runs the VM once for all cases. It fails only when the harness does (no QEMU, no kernel, no
# boot, timeout): a failing case is reported by its own test below.
add_test(NAME vm.boot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-vm.sh --harness-status ${PROJECT_BINARY_DIR}
          ${MWD_VM_OUT_DIR})
set_tests_properties(vm.boot PROPERTIES FIXTURES_SETUP mwd_vm LABELS vm TIMEOUT 900 PROCESSORS 2)

# The per-case tests, from the list written after the build; without it a failing test says so.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/vm_cases_include.cmake "
if(EXISTS \"${MWD_VM_CASES_FILE}\")
  include(\"${MWD_VM_CASES_FILE}\")
else()
  add_test(vm.cases_not_listed \"${CMAKE_COMMAND}\" -E echo
    \"mwd_vm_tests has not been built, so its cases are not known: build it\")
  set_tests_properties(vm.cases_not_listed PROPERTIES WILL_FAIL TRUE LABELS vm)
endif()
")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/vm_cases_include.cmake)
