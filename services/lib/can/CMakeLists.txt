# The CAN frame layout of a raw sample and its codec: pure code on plain structs (no sockets,
# no kernel headers), so the SocketCAN bridge and any test can share it.
add_library(mwd_can
  source/frame_codec.cpp
  source/reassembler.cpp
)
add_library(mwd::can ALIAS mwd_can)
target_include_directories(mwd_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_can PUBLIC mwd::core PRIVATE mwd_warnings)

# The Linux SocketCAN raw socket behind the FramePort seam (frame_port.hpp).
add_library(mwd_socketcan source/socketcan_port.cpp)
add_library(mwd::socketcan ALIAS mwd_socketcan)
target_link_libraries(mwd_socketcan PUBLIC mwd::can PRIVATE mwd_warnings)

# The rig's side of a CAN link, shared by the acquisition's CAN output and the CAN-to-DDS bridge:
# the node map and the `can:` config section, the conversion between raw-sample messages and the
# frame layout, and the CAN output (a MessageBus that writes raw samples as frames). Services
# only: it needs the transport seam, YAML and spdlog.
if(MWD_BUILD_SERVICES)
  # (imported targets are per directory; the transport and runtime targets are made later)
  find_package(spdlog REQUIRED)
  find_package(yaml-cpp REQUIRED)
  add_library(mwd_can_link
    source/node_map.cpp
    source/sample_conversion.cpp
    source/can_link_config.cpp
    source/can_output_bus.cpp
  )
  add_library(mwd::can_link ALIAS mwd_can_link)
  target_link_libraries(mwd_can_link
    PUBLIC mwd::can mwd::base mwd::messages mwd::transport mwd::runtime spdlog::spdlog yaml-cpp
    PRIVATE mwd_warnings)
endif()
