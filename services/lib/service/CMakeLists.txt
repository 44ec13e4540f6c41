# The skeleton every executable's main() is built on, in three layers so that each executable
# links only what it uses: the command line and exit status (mwd::service_cli, CLI11 only, for
# the file tools), the service skeleton (mwd::service: signals, --config, --log-level, the
# logger) and its DDS bus part (mwd::service_bus: the bus: section, bus flags, Fast DDS's log).
add_library(mwd_service_cli
  source/cli_app.cpp
  source/exit_codes.cpp
)
add_library(mwd::service_cli ALIAS mwd_service_cli)
target_include_directories(mwd_service_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_service_cli PUBLIC mwd::core CLI11::CLI11 PRIVATE mwd_version mwd_warnings)

if(MWD_BUILD_SERVICES)
  add_library(mwd_service source/service_app.cpp source/log_repeats.cpp)
  add_library(mwd::service ALIAS mwd_service)
  target_link_libraries(mwd_service PUBLIC mwd::service_cli mwd::runtime spdlog::spdlog yaml-cpp
                                    PRIVATE mwd_warnings)
  if(MWD_WITH_FASTDDS)
    add_library(mwd_service_bus source/bus_options.cpp source/fastdds_log.cpp)
    add_library(mwd::service_bus ALIAS mwd_service_bus)
    target_link_libraries(mwd_service_bus PUBLIC mwd::service mwd::transport_fastdds
                                          PRIVATE fastrtps mwd_warnings)
  endif()
endif()
