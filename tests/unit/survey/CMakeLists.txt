# Survey and trajectory: the core math over closed-form geometry and public reference data.
mwd_add_unit_test(test_survey
  SOURCES test_minimum_curvature.cpp test_survey_references.cpp test_error_model.cpp
  LIBS mwd::core)

# mwd-survey as a real process (built with the tools).
if(TARGET mwd-survey)
  mwd_add_unit_test(test_survey_cli SOURCES test_mwd_survey_cli.cpp LIBS mwd::common
    LABEL integration)
  target_compile_definitions(test_survey_cli PRIVATE MWD_SURVEY_BIN="$<TARGET_FILE:mwd-survey>")
  add_dependencies(test_survey_cli mwd-survey)
  mwd_add_unit_test(test_survey_uncertainty_cli SOURCES test_mwd_survey_uncertainty.cpp
    LIBS mwd::common mwd::core LABEL integration)
  target_compile_definitions(test_survey_uncertainty_cli PRIVATE
    MWD_SURVEY_BIN="$<TARGET_FILE:mwd-survey>")
  add_dependencies(test_survey_uncertainty_cli mwd-survey)
endif()

# mwd-survey on the rig's log store (built with the services).
if(TARGET mwd-survey AND TARGET mwd::log_store)
  mwd_add_unit_test(test_survey_log_store SOURCES test_mwd_survey_log_store.cpp
    LIBS mwd::common mwd::log_store mwd::core LABEL integration)
  target_compile_definitions(test_survey_log_store PRIVATE
    MWD_SURVEY_BIN="$<TARGET_FILE:mwd-survey>")
  add_dependencies(test_survey_log_store mwd-survey)
endif()

# The ISCWSA error model against ISCWSA's published well #1, with the installed terms table.
if(TARGET mwd::common)
  mwd_add_unit_test(test_iscwsa_error_model SOURCES test_iscwsa_error_model.cpp
    LIBS mwd::core mwd::common)
  target_compile_definitions(test_iscwsa_error_model PRIVATE
    MWD_ERROR_MODELS_FILE="${PROJECT_SOURCE_DIR}/deploy/iscwsa/model_terms.csv")
endif()
