mwd_add_unit_test(test_serial_config SOURCES test_serial_config.cpp LIBS mwd::serial LABEL unit)
mwd_add_unit_test(test_serial_port SOURCES test_serial_port.cpp
  LIBS mwd::serial mwd::serial_test_support LABEL integration)
