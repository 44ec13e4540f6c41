# Transport seams (interfaces + an in-process bus for unit tests) and the Fast DDS backend.
add_library(mwd_transport
  source/in_process_bus.cpp
  source/writer_id.cpp
)
add_library(mwd::transport ALIAS mwd_transport)
target_include_directories(mwd_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_transport PUBLIC mwd::base mwd::messages Threads::Threads
  PRIVATE mwd_warnings)

if(MWD_WITH_FASTDDS)
  add_subdirectory(idl_convert)
  add_subdirectory(fastdds)
endif()
