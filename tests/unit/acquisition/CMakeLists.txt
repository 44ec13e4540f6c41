# The acquisition library: the hardware source on fake buses, the service on the in-process bus.
mwd_add_unit_test(test_acquisition
  SOURCES test_acquisition_service.cpp test_hardware_source.cpp test_service_config.cpp
  LIBS mwd::acquisition)
target_include_directories(test_acquisition PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../drivers)
target_compile_definitions(test_acquisition PRIVATE
  MWD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

# mwd-acquisition as a real process (built only with the Fast DDS bus).
if(TARGET mwd-acquisition)
  mwd_add_unit_test(test_mwd_acquisition SOURCES test_mwd_acquisition.cpp
    LIBS mwd::acquisition LABEL integration)
  target_compile_definitions(test_mwd_acquisition PRIVATE
    MWD_ACQUISITION_BIN="$<TARGET_FILE:mwd-acquisition>")
  add_dependencies(test_mwd_acquisition mwd-acquisition)
endif()
