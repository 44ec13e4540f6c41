# mwd-record and mwd-replay: rig topics to and from MCAP files (eProsima DDS Record & Replay's
# conventions). The file side (mwd_recorder) knows nothing of DDS (the rig's topic names only,
# not Fast DDS), so its tests need no bus;
# the Fast DDS side (mwd_recorder_dds) carries payloads verbatim.
if(NOT TARGET mwd::transport_fastdds)
  message(STATUS "mwd-record/mwd-replay: mwd::transport_fastdds not available, not built")
  return()
endif()

add_library(mwd_recorder
  source/channel_qos.cpp
  source/recorder_config.cpp
  source/record_queue.cpp
  source/record_writer.cpp
  source/replay_plan.cpp
)
add_library(mwd::recorder ALIAS mwd_recorder)
target_include_directories(mwd_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_recorder
  PUBLIC mwd::core mwd::mcap mwd::runtime mwd::transport_topics spdlog::spdlog yaml-cpp
  PRIVATE mwd_warnings)

add_library(mwd_recorder_dds
  source/dds_recorder.cpp
  source/dds_replayer.cpp
  source/dds_session.cpp
  source/payload_type.cpp
)
add_library(mwd::recorder_dds ALIAS mwd_recorder_dds)
target_include_directories(mwd_recorder_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/source)
target_link_libraries(mwd_recorder_dds
  PUBLIC mwd::recorder mwd::transport_fastdds
  PRIVATE mwd::idl fastrtps fastcdr mwd_warnings)

add_executable(mwd-record record_main.cpp)
target_link_libraries(mwd-record PRIVATE
  mwd::recorder mwd::recorder_dds mwd::service_bus mwd_version mwd_warnings)

add_executable(mwd-replay replay_main.cpp)
target_link_libraries(mwd-replay PRIVATE
  mwd::recorder mwd::recorder_dds mwd::service_bus mwd_version mwd_warnings)
