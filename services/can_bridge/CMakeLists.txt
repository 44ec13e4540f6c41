# The CAN-to-DDS bridge: frames back to raw samples on the rig's bus (the frame layout, the node
# map and the acquisition's CAN output are in services/lib/can). The logic is a library over
# the FramePort seam so unit tests run it on a fake port.
add_library(mwd_can_bridge
  source/can_bridge.cpp
)
add_library(mwd::can_bridge ALIAS mwd_can_bridge)
target_include_directories(mwd_can_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_can_bridge
  PUBLIC mwd::can_link mwd::transport mwd::runtime spdlog::spdlog yaml-cpp
  PRIVATE mwd_warnings)

if(TARGET mwd::transport_fastdds)
  add_executable(mwd-can-bridge main.cpp)
  target_link_libraries(mwd-can-bridge PRIVATE
    mwd::can_bridge mwd::socketcan mwd::service_bus mwd_version
    mwd_warnings)
endif()
