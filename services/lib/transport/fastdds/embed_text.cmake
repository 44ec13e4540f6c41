# cmake -DINPUT=<file> -DOUTPUT=<header> -DNAMESPACE=<ns> -DNAME=<constant> -P embed_text.cmake
#
# Writes a header with the text of INPUT as `inline constexpr const char NAME[]` in NAMESPACE,
# so a binary carries the file and needs none at run time.
cmake_minimum_required(VERSION 3.22)

file(READ "${INPUT}" text)
if(text MATCHES "\\)mwd_text\"")
  message(FATAL_ERROR "embed_text: ${INPUT} contains the raw string delimiter")
endif()
get_filename_component(input_name "${INPUT}" NAME)
set(header "#pragma once\n// Generated from ${input_name} at build time; do not edit.\n\n")
string(APPEND header "namespace ${NAMESPACE} {\n\n")
string(APPEND header "inline constexpr const char ${NAME}[] = R\"mwd_text(${text})mwd_text\";\n\n")
string(APPEND header "}  // namespace ${NAMESPACE}\n")

if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
  if(old STREQUAL header)
    return()
  endif()
endif()
file(WRITE "${OUTPUT}" "${header}")
