mwd_add_unit_test(test_solver
  SOURCES test_solver_service.cpp test_solver_config.cpp test_solver_reference.cpp
    test_solution_journal.cpp
  LIBS mwd::solver mwd::common mwd::transport mwd::runtime mwd::acquisition)
