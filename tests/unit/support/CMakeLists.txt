# The tests' own support that a failure would hide behind: the DDS domain lock.
mwd_add_unit_test(test_support_domain SOURCES test_test_domain.cpp)
