# Simulator scenarios: the Earth field, sensor errors and each tool's attitude program, parsed
# from YAML. Shared by the acquisition's simulator and the rig-depth simulation.

# The demo scenario is compiled in, so the binaries run with no files at all.
set(MWD_DEMO_SCENARIO_FILE ${PROJECT_SOURCE_DIR}/deploy/scenarios/demo.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MWD_DEMO_SCENARIO_FILE})
file(READ ${MWD_DEMO_SCENARIO_FILE} MWD_DEMO_SCENARIO_TEXT)
configure_file(source/embedded_scenario.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scenario.cpp @ONLY)

add_library(mwd_scenario
  source/scenario.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scenario.cpp
)
add_library(mwd::scenario ALIAS mwd_scenario)
target_include_directories(mwd_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_scenario
  PUBLIC mwd::core yaml-cpp
  PRIVATE mwd::drivers mwd::runtime mwd_warnings)
