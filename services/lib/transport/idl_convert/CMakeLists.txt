# Conversion between the message structs and the types fastddsgen generates from idl/: the one
# place that knows both. The Fast DDS backend links it privately, so the generated types reach
# no service; its tests link it to check every field.
add_library(mwd_idl_convert source/idl_convert.cpp)
add_library(mwd::idl_convert ALIAS mwd_idl_convert)
target_include_directories(mwd_idl_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_idl_convert
  PUBLIC mwd::idl mwd::transport mwd::base
  PRIVATE mwd_warnings)
