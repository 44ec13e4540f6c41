add_subdirectory(solve)
add_subdirectory(turntable)
