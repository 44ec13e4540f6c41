# The simulated rig depth: drilling while the attitude moves, still while it holds.
mwd_add_unit_test(test_depth SOURCES test_drilling_profile.cpp LIBS mwd::depth)
