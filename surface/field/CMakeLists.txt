add_executable(mwd-field main.cpp field_csv.cpp)
target_include_directories(mwd-field PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd-field PRIVATE mwd::core mwd::common mwd::service_cli CLI11::CLI11 mwd_version mwd_warnings)
