# The MCAP library: round trips for every compression, byte layout against the spec, damaged and
# truncated files, recovery; and mwd-mcap as a real process.
mwd_add_unit_test(test_mcap
  SOURCES test_mcap_roundtrip.cpp test_mcap_layout.cpp test_mcap_damage.cpp test_mcap_memory.cpp
  LIBS mwd::mcap)

if(TARGET mwd-mcap)
  mwd_add_unit_test(test_mcap_cli
    SOURCES test_mcap_cli.cpp
    LIBS mwd::mcap nlohmann_json::nlohmann_json mwd_version)
  target_compile_definitions(test_mcap_cli PRIVATE MWD_MCAP_TOOL="$<TARGET_FILE:mwd-mcap>")
  add_dependencies(test_mcap_cli mwd-mcap)
endif()

# The writer on a real full file system (a small tmpfs: root, as CI runs).
mwd_add_unit_test(test_mcap_full_disk SOURCES test_mcap_full_disk.cpp LIBS mwd::mcap
  LABEL integration TIMEOUT 60)
