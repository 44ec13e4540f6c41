# mwd-survey: trajectory CSV and plan/section plots from survey stations; with the services
# built, also the survey stations of the rig's log store (list, exclude, include, set depth).

# The ISCWSA error models are compiled in, so the binary runs with no data files at all.
set(MWD_ERROR_MODELS_FILE ${PROJECT_SOURCE_DIR}/deploy/iscwsa/model_terms.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MWD_ERROR_MODELS_FILE})
file(READ ${MWD_ERROR_MODELS_FILE} MWD_ERROR_MODELS_TEXT)
configure_file(installed_error_models.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/installed_error_models.cpp @ONLY)

add_executable(mwd-survey main.cpp survey_table.cpp plot_svg.cpp png_converter.cpp
  uncertainty_command.cpp msa_command.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/installed_error_models.cpp)
target_include_directories(mwd-survey PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd-survey PRIVATE mwd::core mwd::common mwd::service_cli mwd_version mwd_warnings)
if(TARGET mwd::log_store)
  target_sources(mwd-survey PRIVATE log_store_commands.cpp)
  target_link_libraries(mwd-survey PRIVATE mwd::log_store)
  target_compile_definitions(mwd-survey PRIVATE MWD_SURVEY_WITH_LOG_STORE)
endif()
