# The example configs of deploy/config/ against the services' readers and built-in defaults.
mwd_add_unit_test(test_example_configs
  SOURCES test_example_configs.cpp
  LIBS mwd::acquisition mwd::gateway mwd::solver mwd::can_link mwd::service_bus)
target_compile_definitions(test_example_configs PRIVATE MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET mwd::dashboard_lib)
  target_link_libraries(test_example_configs PRIVATE mwd::dashboard_lib)
  target_compile_definitions(test_example_configs PRIVATE MWD_HAVE_DASHBOARD)
endif()
