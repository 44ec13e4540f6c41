# The Fast DDS backend of the MessageBus seam. The generated IDL types (mwd::idl) stay
# private to it.
set(_mwd_profiles ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_single_host.xml)
set(_mwd_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_mwd_profiles_header ${_mwd_generated}/mwd_embedded_profiles.hpp)

# The single-host profiles go into the library, so a service runs with no files at all.
add_custom_command(
  OUTPUT ${_mwd_profiles_header}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${_mwd_profiles} -DOUTPUT=${_mwd_profiles_header}
          -DNAMESPACE=mwd::transport::fastdds -DNAME=kEmbeddedProfiles
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${_mwd_profiles} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding deploy/fastdds/mwd_single_host.xml"
  VERBATIM)

# The rig's topics as DDS names them (topic, type name, IDL text, profile names) and the
# built-in profiles: plain strings, no Fast DDS, so the recorder's file side can use them.
add_library(mwd_transport_topics
  source/fastdds_topics.cpp
  ${_mwd_profiles_header}
)
add_library(mwd::transport_topics ALIAS mwd_transport_topics)
target_include_directories(mwd_transport_topics
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${_mwd_generated})
target_link_libraries(mwd_transport_topics PUBLIC mwd::messages PRIVATE mwd::idl_text mwd_warnings)

add_library(mwd_transport_fastdds
  source/fastdds_bus.cpp
  source/shared_memory_ports.cpp
  source/fastdds_security.cpp
  source/security_check.cpp
)
add_library(mwd::transport_fastdds ALIAS mwd_transport_fastdds)
target_include_directories(mwd_transport_fastdds
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/source)
target_link_libraries(mwd_transport_fastdds
  PUBLIC mwd::transport mwd::transport_topics mwd::runtime yaml-cpp spdlog::spdlog CLI11::CLI11
  PRIVATE mwd::idl mwd::idl_convert fastrtps fastcdr OpenSSL::Crypto mwd_warnings)
