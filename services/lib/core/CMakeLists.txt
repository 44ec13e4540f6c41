# The attitude core: pure math on plain structs. Depends on the base library and Eigen only;
# knows nothing of DDS, CAN, serial, files, text formats or logging (the core-only build and
# cmake/check_core_includes.cmake hold it so).

add_library(mwd_core
  source/axis_mounting.cpp
  source/attitude_solver.cpp
  source/qc_flags.cpp
  source/mag_calibration.cpp
  source/geomagnetism.cpp
  source/legacy_frame.cpp
  source/survey_detector.cpp
  source/sensor_simulator.cpp
  source/multi_station.cpp
  source/survey/minimum_curvature.cpp
  source/survey/trajectory.cpp
  source/survey/error_model.cpp
)
add_library(mwd::core ALIAS mwd_core)
target_include_directories(mwd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_core PUBLIC mwd::base Eigen3::Eigen PRIVATE mwd_warnings)
