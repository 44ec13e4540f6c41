mwd_add_unit_test(test_core
  SOURCES
    test_angles.cpp
    test_axis_mounting.cpp
    test_attitude_exact.cpp
    test_attitude_paper_models.cpp
    test_toolface.cpp
    test_qc.cpp
    test_sensor_simulator.cpp
    test_mag_calibration.cpp
    test_legacy_frame_encoder.cpp test_legacy_frame_decoder.cpp test_legacy_frame_corruption.cpp
    test_survey_detector.cpp
    test_multi_station.cpp
    test_geomagnetism.cpp
  LIBS mwd::core)
