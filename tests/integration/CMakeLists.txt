# The rig as real processes: each test starts the services from build/bin on its own DDS domain.
set(MWD_RIG_EXECUTABLES mwd-acquisition mwd-solver mwd-gateway mwd-rig-depth)
mwd_add_unit_test(test_rig
  SOURCES test_rig.cpp test_rig_bad_input.cpp test_rig_wits.cpp test_rig_depth.cpp
  LIBS mwd::core mwd::common mwd::log_store mwd::transport_fastdds
  LABEL integration)
target_compile_definitions(test_rig PRIVATE
  MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_rig ${MWD_RIG_EXECUTABLES})
