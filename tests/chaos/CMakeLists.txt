# The chaos driver: the whole rig as real processes, services killed with SIGKILL at seeded
# moments and restarted (label chaos; tests/chaos/run_chaos.sh runs a long one).
if(NOT TARGET mwd::recorder)
  return()
endif()
set(MWD_CHAOS_EXECUTABLES
  mwd-acquisition mwd-solver mwd-gateway mwd-record mwd-rig-depth mwd-mcap)
mwd_add_unit_test(test_chaos
  SOURCES test_chaos.cpp
  LIBS mwd::core mwd::log_store mwd::mcap mwd::transport_fastdds SQLite::SQLite3
  EXECUTABLES ${MWD_CHAOS_EXECUTABLES}
  LABEL chaos)

# The same seeded run over shared memory (the single-host profile every binary has built in):
# a killed participant's ports are never taken again (docs/RIG.md).
add_test(NAME ChaosTest.over_shared_memory_sigkill_of_any_service_loses_and_duplicates_nothing
  COMMAND test_chaos --gtest_filter=ChaosTest.sigkill_of_any_service_loses_and_duplicates_nothing)
set_tests_properties(ChaosTest.over_shared_memory_sigkill_of_any_service_loses_and_duplicates_nothing
  PROPERTIES LABELS chaos TIMEOUT 600
  ENVIRONMENT "MWD_TEST_QOS_FILE=${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_single_host.xml")
