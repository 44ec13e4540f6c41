# The DDS types of the rig. fastddsgen generates their C++ type support at build time into the
# build tree (nothing generated is committed); the IDL text itself is embedded as string
# constants (mwd/idl/idl_text.hpp) so a recorder can store it as the MCAP schema.
find_program(MWD_FASTDDSGEN fastddsgen REQUIRED)

set(_mwd_idl_names raw_sample attitude mag_calibration survey_station service_health rig_depth)
set(_mwd_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/mwd)
set(_mwd_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_mwd_gen_dir ${_mwd_gen_root}/mwd/idl)

set(_mwd_idl_files)
set(_mwd_gen_sources)
set(_mwd_gen_headers)
foreach(_name IN LISTS _mwd_idl_names)
  list(APPEND _mwd_idl_files ${_mwd_idl_dir}/${_name}.idl)
  list(APPEND _mwd_gen_sources ${_mwd_gen_dir}/${_name}.cxx ${_mwd_gen_dir}/${_name}PubSubTypes.cxx)
  list(APPEND _mwd_gen_headers ${_mwd_gen_dir}/${_name}.h ${_mwd_gen_dir}/${_name}PubSubTypes.h)
endforeach()

# fastddsgen refuses to write into a directory that does not exist yet. Its preprocessing goes to
# a temporary directory of this build's own: in the shared system one, two builds on one machine
# overwrite each other's files.
set(_mwd_gen_tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-tmp)
add_custom_command(
  OUTPUT ${_mwd_gen_sources} ${_mwd_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_mwd_gen_dir} ${_mwd_gen_tmp}
  COMMAND ${MWD_FASTDDSGEN} -replace -t ${_mwd_gen_tmp} -d ${_mwd_gen_dir} -I ${_mwd_idl_dir}
          ${_mwd_idl_files}
  DEPENDS ${_mwd_idl_files}
  COMMENT "fastddsgen: generating type support for ${_mwd_idl_names}"
  VERBATIM)

# The IDL text, includes resolved, one constant per type.
set(_mwd_idl_text ${_mwd_gen_dir}/idl_text.hpp)
add_custom_command(
  OUTPUT ${_mwd_idl_text}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${_mwd_idl_dir} "-DIDL_NAMES=${_mwd_idl_names}"
          -DOUTPUT=${_mwd_idl_text} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${_mwd_idl_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  COMMENT "Embedding the IDL text"
  VERBATIM)

# The IDL text alone (string constants, no Fast DDS): for code that names the rig's types
# without linking the type support.
add_custom_target(mwd_idl_text_generated DEPENDS ${_mwd_idl_text})
add_library(mwd_idl_text INTERFACE)
add_library(mwd::idl_text ALIAS mwd_idl_text)
target_include_directories(mwd_idl_text SYSTEM INTERFACE ${_mwd_gen_root})
add_dependencies(mwd_idl_text mwd_idl_text_generated)

add_library(mwd_idl ${_mwd_gen_sources} ${_mwd_gen_headers} ${_mwd_idl_text})
add_library(mwd::idl ALIAS mwd_idl)
# Generated code is not held to the project's warning flags; SYSTEM keeps its headers' warnings
# out of the code that includes them.
target_include_directories(mwd_idl SYSTEM PUBLIC ${_mwd_gen_root})
target_link_libraries(mwd_idl PUBLIC fastcdr fastrtps)
set_target_properties(mwd_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
