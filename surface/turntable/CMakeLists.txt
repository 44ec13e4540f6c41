add_executable(mwd-turntable main.cpp turntable.cpp)
target_include_directories(mwd-turntable PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mwd-turntable PRIVATE MWD_VERSION="${PROJECT_VERSION}")
target_link_libraries(mwd-turntable PRIVATE mwd::core CLI11::CLI11 mwd_warnings)
