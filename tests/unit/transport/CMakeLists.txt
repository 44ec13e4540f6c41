# The Fast DDS backend: conversion, config, profiles (unit) and real participants on a private
# domain with the loopback profile (integration).
set(_mwd_qos_test_file ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_test_loopback.xml)

mwd_add_unit_test(test_transport_fastdds
  SOURCES test_convert.cpp test_fastdds_topics.cpp
          test_fastdds_bus_errors.cpp test_fastdds_profiles.cpp
  LIBS mwd::transport_fastdds mwd::idl_convert CLI11::CLI11)
# Fast DDS keeps one set of profile names per process: the built-in profiles get their own.
mwd_add_unit_test(test_transport_fastdds_builtin_profiles
  SOURCES test_fastdds_profiles.cpp
  LIBS mwd::transport_fastdds mwd::idl)
target_compile_definitions(test_transport_fastdds_builtin_profiles PRIVATE MWD_PROFILES_BUILTIN)

mwd_add_unit_test(test_fastdds_bus
  SOURCES test_fastdds_bus.cpp asan_options.cpp
  LIBS mwd::transport_fastdds
  LABEL integration)
# The MessageBus contract over every backend: the in-process bus and the Fast DDS bus.
mwd_add_unit_test(test_message_bus_contract
  SOURCES test_message_bus_contract.cpp asan_options.cpp
  LIBS mwd::transport mwd::transport_fastdds
  LABEL integration)
# Exclusive ownership (a hot-standby solver): the strongest writer's samples, then the next's.
mwd_add_unit_test(test_fastdds_ownership
  SOURCES test_fastdds_ownership.cpp asan_options.cpp
  LIBS mwd::transport_fastdds
  LABEL integration)
# Instances at the profiles' limit: tools that come and go, a flood of keys against a key filter.
mwd_add_unit_test(test_fastdds_instances
  SOURCES test_fastdds_instances.cpp asan_options.cpp
  LIBS mwd::transport_fastdds fastrtps
  LABEL integration TIMEOUT 120)
# The participant id on shared memory (the backend's own source: not part of its interface).
mwd_add_unit_test(test_shared_memory_ports
  SOURCES test_shared_memory_ports.cpp
  LIBS mwd::transport_fastdds fastrtps)
target_include_directories(test_shared_memory_ports PRIVATE
  ${PROJECT_SOURCE_DIR}/services/lib/transport/fastdds/source)
mwd_add_unit_test(test_fastdds_bus_builtin
  SOURCES test_fastdds_bus_builtin.cpp asan_options.cpp
  LIBS mwd::transport_fastdds
  LABEL integration)

foreach(_test test_transport_fastdds test_transport_fastdds_builtin_profiles test_fastdds_bus
              test_fastdds_bus_builtin test_message_bus_contract test_fastdds_ownership
              test_fastdds_instances)
  target_compile_definitions(${_test} PRIVATE
    MWD_QOS_TEST_FILE="${_mwd_qos_test_file}" MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
