# mwd-rig-depth: the rig's depth on the bus, simulated from a scenario tool or entered by hand.
add_library(mwd_depth source/drilling_profile.cpp)
add_library(mwd::depth ALIAS mwd_depth)
target_include_directories(mwd_depth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_depth PUBLIC mwd::scenario mwd::core PRIVATE mwd_warnings)

if(TARGET mwd::transport_fastdds)
  add_executable(mwd-rig-depth main.cpp)
  target_link_libraries(mwd-rig-depth PRIVATE
    mwd::depth mwd::service_bus mwd_version
    mwd_warnings)
endif()
