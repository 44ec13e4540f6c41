# The gateway: attitude from the bus to legacy 7-byte serial frames and to the log store. The
# logic is a library (tests link it); main.cpp picks the Fast DDS bus and reads the config.
add_library(mwd_gateway
  source/frame_policy.cpp
  source/gateway_config.cpp
  source/gateway_service.cpp
  source/line_pacer.cpp
  source/history_catch_up.cpp
  source/wits_output.cpp
  source/wits_sink.cpp
)
add_library(mwd::gateway ALIAS mwd_gateway)
target_include_directories(mwd_gateway PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_gateway
  PUBLIC mwd::core mwd::transport mwd::serial mwd::log_store mwd::wits spdlog::spdlog yaml-cpp
         Threads::Threads
  PRIVATE mwd::runtime mwd_warnings)

if(MWD_WITH_FASTDDS)
  add_executable(mwd-gateway main.cpp)
  target_link_libraries(mwd-gateway PRIVATE mwd::gateway mwd::service_bus mwd_version mwd_warnings)
endif()
