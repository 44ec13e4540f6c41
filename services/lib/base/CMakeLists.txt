# The bottom of the dependency graph: Status/Result, the clocks and CRC-32. Header-only, the standard
# library only; every other library may use it, it uses none.
add_library(mwd_base INTERFACE)
add_library(mwd::base ALIAS mwd_base)
target_include_directories(mwd_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
