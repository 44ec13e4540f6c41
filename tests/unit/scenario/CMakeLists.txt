# Simulator scenarios: parsing, the shipped examples, true attitudes along a program.
mwd_add_unit_test(test_scenario SOURCES test_scenario.cpp LIBS mwd::scenario)
target_compile_definitions(test_scenario PRIVATE
  MWD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
