add_executable(mwd-solve main.cpp solve_csv.cpp)
target_include_directories(mwd-solve PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd-solve PRIVATE mwd::core mwd::common mwd::service_cli mwd_version mwd_warnings)
