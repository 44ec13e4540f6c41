# DDS Security (docs/SECURITY.md): the PKI script's outputs, and the rig secured as real processes.
# One PKI per ctest run (mwd-pki takes seconds), made fresh by the fixture; a test that changes
# files changes a copy. Run alone, the test binary makes its own.
set(MWD_TEST_PKI_DIR ${CMAKE_CURRENT_BINARY_DIR}/pki)
add_test(NAME security_make_pki
  COMMAND bash -c "rm -rf \"$1\" && bash \"$0\" init \"$1\""
          ${PROJECT_SOURCE_DIR}/deploy/security/mwd-pki ${MWD_TEST_PKI_DIR})
set_tests_properties(security_make_pki PROPERTIES LABELS security FIXTURES_SETUP security_pki)

mwd_add_unit_test(test_security
  SOURCES test_pki.cpp test_secure_rig.cpp test_secure_identities.cpp test_secure_hosts.cpp
  LIBS mwd::core mwd::common mwd::log_store
  EXECUTABLES mwd-solver mwd-acquisition mwd-gateway mwd-monitor mwd-log
  LABEL security
  FIXTURE security_pki)
target_include_directories(test_security PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(test_security PRIVATE MWD_TEST_PKI_DIR="${MWD_TEST_PKI_DIR}")

# deploy/rig.sh --secure, the whole rig (the mwd-rig target builds what it starts).
add_test(NAME security_rig_sh
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_secure.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE_DIR:mwd-solver>)
set_tests_properties(security_rig_sh PROPERTIES LABELS security TIMEOUT 120)
add_dependencies(test_security mwd-rig)
