# mwd-acquisition: the hardware source (the drivers of mwd::drivers), the simulator source (a
# scenario of mwd::scenario) and the service that publishes raw samples. The logic is a library so tests link it.

add_library(mwd_acquisition
  source/simulator_source.cpp
  source/hardware_source.cpp
  source/pacing.cpp
  source/acquisition_service.cpp
  source/service_config.cpp
)
add_library(mwd::acquisition ALIAS mwd_acquisition)
target_include_directories(mwd_acquisition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_acquisition
  PUBLIC mwd::core mwd::drivers mwd::scenario mwd::transport mwd::runtime mwd::can_link spdlog::spdlog yaml-cpp
  PRIVATE mwd_warnings)

# The executable needs the Fast DDS bus; without it the library and its tests still build.
if(TARGET mwd::transport_fastdds)
  add_executable(mwd-acquisition main.cpp)
  target_link_libraries(mwd-acquisition PRIVATE
    mwd::acquisition mwd::service_bus mwd::socketcan mwd_version mwd_warnings)
else()
  message(STATUS "mwd-acquisition: mwd::transport_fastdds not available, executable not built")
endif()
