# mwd-calibrate: magnetometer calibration of a tool. The procedures, sources and report are a
# library, so unit tests reach them without a bus or a terminal; main.cpp picks Fast DDS.
add_library(mwd_calibrate_lib
  calibrate_config.cpp
  calibrate_run.cpp
  coverage.cpp
  procedures.cpp
  report.cpp
  sample_sources.cpp
)
add_library(mwd::calibrate_lib ALIAS mwd_calibrate_lib)
target_include_directories(mwd_calibrate_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd_calibrate_lib
  PUBLIC mwd::core mwd::transport mwd::service_cli spdlog::spdlog yaml-cpp
  PRIVATE mwd::common mwd::solver mwd::runtime nlohmann_json::nlohmann_json mwd_warnings)

add_executable(mwd-calibrate main.cpp)
target_link_libraries(mwd-calibrate PRIVATE mwd::calibrate_lib mwd::service_bus mwd_version mwd_warnings)
