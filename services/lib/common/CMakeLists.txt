# Edge utilities shared by the executables: CSV reading and writing, calibration files and
# their JSON text form, ISCWSA error-model term tables, geomagnetic model files and the site
# reference field taken from them.

# The built-in geomagnetic models (deploy/wmm/) go into the library, so no tool needs the files
# at run time.
set(_mwd_wmm_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_mwd_wmm_headers)
foreach(_model 2025 2020)
  set(_cof ${PROJECT_SOURCE_DIR}/deploy/wmm/WMM${_model}.COF)
  set(_header ${_mwd_wmm_generated}/mwd_embedded_wmm${_model}.hpp)
  add_custom_command(
    OUTPUT ${_header}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${_cof} -DOUTPUT=${_header}
            -DNAMESPACE=mwd::common -DNAME=kEmbeddedWmm${_model}
            -P ${PROJECT_SOURCE_DIR}/services/lib/transport/fastdds/embed_text.cmake
    DEPENDS ${_cof} ${PROJECT_SOURCE_DIR}/services/lib/transport/fastdds/embed_text.cmake
    COMMENT "Embedding deploy/wmm/WMM${_model}.COF"
    VERBATIM)
  list(APPEND _mwd_wmm_headers ${_header})
endforeach()

add_library(mwd_common
  source/csv.cpp
  source/csv_rows.cpp
  source/calibration_file.cpp
  source/calibration_json.cpp
  source/error_model_file.cpp
  source/geomagnetic_model.cpp
  source/site_reference.cpp
  source/text_file.cpp
  ${_mwd_wmm_headers}
)
add_library(mwd::common ALIAS mwd_common)
target_include_directories(mwd_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${_mwd_wmm_generated})
target_link_libraries(mwd_common PUBLIC mwd::core PRIVATE nlohmann_json::nlohmann_json mwd_warnings)
