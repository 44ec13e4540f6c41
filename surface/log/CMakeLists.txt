# mwd-log: log store queries and CSV/JSON export. The formatting is a small library so that
# unit tests reach it without a process.
add_library(mwd_log_export export.cpp iso_time.cpp)
add_library(mwd::log_export ALIAS mwd_log_export)
target_include_directories(mwd_log_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd_log_export
  PUBLIC mwd::log_store mwd::core
  PRIVATE mwd::common nlohmann_json::nlohmann_json mwd_warnings)

add_executable(mwd-log main.cpp)
target_link_libraries(mwd-log PRIVATE mwd::log_export mwd::log_store mwd::service
                                      mwd_version mwd_warnings)
