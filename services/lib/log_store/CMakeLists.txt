# The attitude log store (SQLite, WAL) and its background writer.
add_library(mwd_log_store
  source/attitude_rows.cpp
  source/attitudes.cpp
  source/edit_trail.cpp
  source/gaps.cpp
  source/log_store.cpp
  source/migrations.cpp
  source/stations.cpp
  source/log_writer.cpp
  source/sqlite_util.cpp
)
add_library(mwd::log_store ALIAS mwd_log_store)
target_include_directories(mwd_log_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_log_store
  PUBLIC mwd::core mwd::messages spdlog::spdlog Threads::Threads
  PRIVATE SQLite::SQLite3 mwd_warnings)
