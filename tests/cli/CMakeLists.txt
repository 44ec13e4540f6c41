# Command-line tools run as real processes on real input.
mwd_add_unit_test(test_cli SOURCES test_mwd_solve.cpp test_mwd_turntable.cpp test_mwd_field.cpp
  LIBS mwd::common LABEL integration)
target_compile_definitions(test_cli PRIVATE
  MWD_SOLVE_BIN="$<TARGET_FILE:mwd-solve>" MWD_TURNTABLE_BIN="$<TARGET_FILE:mwd-turntable>"
  MWD_FIELD_BIN="$<TARGET_FILE:mwd-field>" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli mwd-solve mwd-turntable mwd-field)
