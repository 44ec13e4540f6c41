# The CAN frame layout: codec round trips and refusals, streaming reassembly, and the DBC file
# checked against the codec's signal table.
mwd_add_unit_test(test_can
  SOURCES test_frame_codec.cpp test_reassembler.cpp test_dbc_consistency.cpp
  LIBS mwd::can)
target_compile_definitions(test_can PRIVATE MWD_CAN_DBC="${PROJECT_SOURCE_DIR}/deploy/can/mwd.dbc")
