mwd_add_unit_test(test_solver
  SOURCES test_solver_service.cpp test_solver_config.cpp
  LIBS mwd::solver mwd::transport mwd::runtime)
