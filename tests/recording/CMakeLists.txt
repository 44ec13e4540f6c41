# mwd-record and mwd-replay: the file side without DDS (unit), and the rig recorded and replayed
# as real processes on private DDS domains (integration).
if(NOT TARGET mwd::recorder)
  return()
endif()

mwd_add_unit_test(test_recording_unit
  SOURCES test_record_writer.cpp test_replay_plan.cpp test_recorder_config.cpp
  LIBS mwd::recorder mwd::mcap)

set(MWD_RECORDING_EXECUTABLES
  mwd-acquisition mwd-solver mwd-gateway mwd-record mwd-replay mwd-mcap)
mwd_add_unit_test(test_recording
  SOURCES test_recording.cpp test_replay.cpp
  LIBS mwd::core mwd::log_store mwd::mcap mwd::recorder mwd::transport_fastdds mwd_version
  EXECUTABLES ${MWD_RECORDING_EXECUTABLES}
  LABEL integration)

# mwd-record filling a small tmpfs (root, as CI runs).
mwd_add_unit_test(test_record_full_disk
  SOURCES test_record_full_disk.cpp
  LIBS mwd::core mwd::log_store mwd::mcap mwd::transport_fastdds
  EXECUTABLES mwd-record mwd-mcap
  LABEL integration TIMEOUT 90)
