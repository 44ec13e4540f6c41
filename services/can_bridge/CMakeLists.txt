# The CAN side of the rig: the acquisition's CAN output (a MessageBus that sends raw samples as
# frames) and the CAN-to-DDS bridge (frames back to raw samples on the rig's bus). The logic is
# a library over the FramePort seam so unit tests run it on a fake port.
add_library(mwd_can_bridge
  source/node_map.cpp
  source/sample_conversion.cpp
  source/can_output_bus.cpp
  source/can_bridge.cpp
  source/can_link_config.cpp
)
add_library(mwd::can_bridge ALIAS mwd_can_bridge)
target_include_directories(mwd_can_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_can_bridge
  PUBLIC mwd::can mwd::transport mwd::runtime spdlog::spdlog yaml-cpp
  PRIVATE mwd_warnings)

if(TARGET mwd::transport_fastdds)
  add_executable(mwd-can-bridge main.cpp)
  target_link_libraries(mwd-can-bridge PRIVATE
    mwd::can_bridge mwd::socketcan mwd::service_bus mwd_version
    mwd_warnings)
endif()
