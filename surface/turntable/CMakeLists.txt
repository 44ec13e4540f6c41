add_executable(mwd-turntable main.cpp turntable.cpp station_accuracy.cpp)
target_include_directories(mwd-turntable PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd-turntable PRIVATE mwd::core mwd::service_cli mwd_version mwd_warnings)
