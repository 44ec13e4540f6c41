# The log store and mwd-log on real SQLite files.
mwd_add_unit_test(test_log_store
  SOURCES test_log_store.cpp test_log_store_migrations.cpp test_log_writer.cpp test_log_export.cpp
    test_survey_edits.cpp test_sequence_gaps.cpp
  LIBS mwd::log_store mwd::log_export SQLite::SQLite3 nlohmann_json::nlohmann_json spdlog::spdlog)

# mwd-log as a real process.
mwd_add_unit_test(test_mwd_log
  SOURCES test_mwd_log.cpp
  LIBS mwd::log_store mwd::common SQLite::SQLite3 nlohmann_json::nlohmann_json mwd_version
  LABEL integration)
target_compile_definitions(test_mwd_log PRIVATE MWD_LOG_BIN="$<TARGET_FILE:mwd-log>")
add_dependencies(test_mwd_log mwd-log)

# The store and its writer on a real full file system (a small tmpfs: needs root, as CI runs).
mwd_add_unit_test(test_log_store_full_disk
  SOURCES test_full_disk.cpp
  LIBS mwd::log_store SQLite::SQLite3 spdlog::spdlog
  LABEL integration TIMEOUT 60)
