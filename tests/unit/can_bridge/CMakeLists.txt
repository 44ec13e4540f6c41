# The CAN side of the rig over a fake port: the acquisition's CAN output, the bridge's
# reassembly and fault handling, its reconnects, and the shared `can:` config. The real
# SocketCAN stack is exercised in tests/vm/.
mwd_add_unit_test(test_can_bridge
  SOURCES test_can_bridge.cpp test_can_link_config.cpp test_socketcan_port.cpp
  LIBS mwd::can_bridge mwd::can_link mwd::socketcan)
