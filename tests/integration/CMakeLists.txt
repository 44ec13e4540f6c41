# The rig as real processes: each test starts the services from build/bin on its own DDS domain.
set(MWD_RIG_EXECUTABLES mwd-acquisition mwd-solver mwd-gateway mwd-rig-depth)
mwd_add_unit_test(test_rig
  SOURCES test_rig.cpp test_rig_bad_input.cpp test_rig_wits.cpp test_rig_depth.cpp
    test_rig_reference.cpp test_rig_standby.cpp
  LIBS mwd::core mwd::common mwd::log_store mwd::transport_fastdds mwd::acquisition
  EXECUTABLES ${MWD_RIG_EXECUTABLES}
  LABEL integration)

# Tools come and go: 5000 tool ids through the solver, a flood outside its allow-list.
mwd_add_unit_test(test_rig_tools
  SOURCES test_rig_tools.cpp
  LIBS mwd::core mwd::log_store mwd::transport_fastdds fastrtps mwd::acquisition
  EXECUTABLES mwd-solver
  LABEL integration TIMEOUT 120)

# Every executable's command line: the one skeleton's flags and exit status.
mwd_add_unit_test(test_executables_cli SOURCES test_executables_cli.cpp LABEL unit)
target_compile_definitions(test_executables_cli PRIVATE MWD_BIN_DIR="$<TARGET_FILE_DIR:mwd-solver>")
add_dependencies(test_executables_cli mwd-acquisition mwd-solver mwd-gateway mwd-can-bridge
  mwd-rig-depth mwd-record mwd-replay mwd-calibrate mwd-log mwd-mcap mwd-monitor mwd-solve
  mwd-survey mwd-turntable mwd-field mwd-dashboard)
if(MWD_BUILD_BENCHMARKS)  # bench/ comes later in the tree: its targets are not known yet
  add_dependencies(test_executables_cli mwd-bare-relay mwd-pipeline-latency)
  target_compile_definitions(test_executables_cli PRIVATE MWD_WITH_LATENCY_BENCH=1)
endif()

# The rig with its log store on a small tmpfs that fills and frees (root, as CI runs).
mwd_add_unit_test(test_rig_disk
  SOURCES test_rig_disk.cpp
  LIBS mwd::core mwd::common mwd::log_store mwd::transport_fastdds
  EXECUTABLES ${MWD_RIG_EXECUTABLES}
  LABEL integration TIMEOUT 120)
