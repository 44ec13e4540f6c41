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
  LABEL chaos)
target_compile_definitions(test_chaos PRIVATE
  MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-record>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_chaos ${MWD_CHAOS_EXECUTABLES})
