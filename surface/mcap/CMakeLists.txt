# mwd-mcap: inspect, print and recover MCAP recordings (services/lib/mcap). A file tool: no
# logging library, no config file.
add_executable(mwd-mcap main.cpp)
target_link_libraries(mwd-mcap PRIVATE mwd::mcap mwd::service_cli nlohmann_json::nlohmann_json
                                       mwd_version mwd_warnings)
