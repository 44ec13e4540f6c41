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
