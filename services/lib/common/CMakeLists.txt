# Edge utilities shared by the executables: CSV reading and writing, calibration files and
# their JSON text form.
add_library(mwd_common
  source/csv.cpp
  source/calibration_file.cpp
  source/calibration_json.cpp
  source/error_model_file.cpp
)
add_library(mwd::common ALIAS mwd_common)
target_include_directories(mwd_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_common PUBLIC mwd::core PRIVATE nlohmann_json::nlohmann_json mwd_warnings)
