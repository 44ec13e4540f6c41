# mwd-acquisition: sensor drivers (ADIS16209 on SPI, HMC5843 on I2C), the simulator source and
# the service that publishes raw samples. The logic is a library so tests link it.

# The demo scenario is compiled in, so the binary runs with no files at all.
set(MWD_DEMO_SCENARIO_FILE ${PROJECT_SOURCE_DIR}/deploy/scenarios/demo.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MWD_DEMO_SCENARIO_FILE})
file(READ ${MWD_DEMO_SCENARIO_FILE} MWD_DEMO_SCENARIO_TEXT)
configure_file(source/embedded_scenario.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scenario.cpp @ONLY)

add_library(mwd_acquisition
  source/adis16209.cpp
  source/hmc5843.cpp
  source/linux_bus.cpp
  source/scenario.cpp
  source/simulator_source.cpp
  source/hardware_source.cpp
  source/pacing.cpp
  source/acquisition_service.cpp
  source/service_config.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scenario.cpp
)
add_library(mwd::acquisition ALIAS mwd_acquisition)
target_include_directories(mwd_acquisition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_acquisition
  PUBLIC mwd::core mwd::transport mwd::runtime mwd::can_link spdlog::spdlog yaml-cpp
  PRIVATE mwd_warnings)

# The executable needs the Fast DDS bus; without it the library and its tests still build.
if(TARGET mwd::transport_fastdds)
  add_executable(mwd-acquisition main.cpp)
  target_link_libraries(mwd-acquisition PRIVATE
    mwd::acquisition mwd::service_bus mwd::socketcan mwd_version mwd_warnings)
else()
  message(STATUS "mwd-acquisition: mwd::transport_fastdds not available, executable not built")
endif()
