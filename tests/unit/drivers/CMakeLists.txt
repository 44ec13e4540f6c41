# The sensor drivers on fake buses (fake_buses.hpp, also used by the acquisition's tests).
mwd_add_unit_test(test_drivers SOURCES test_adis16209.cpp test_hmc5843.cpp LIBS mwd::drivers)
