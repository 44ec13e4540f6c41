# The pipeline latency tool: publishes raw samples like the acquisition service, runs the real
# mwd-solver and mwd-gateway as child processes, and measures publish -> attitude and publish ->
# serial frame, beside a bare Fast DDS relay (mwd-bare-relay) of the same message size.
# A benchmark, not a test (docs/BENCHMARKS.md says how to run it); its smoke run across hosts,
# bench/latency/across-hosts.sh for one tool, is the hosts test test_hosts_bench.

# The bare relay: raw sample in, an attitude of the solver's size out, with Fast DDS directly
# and the generated types (no conversion, no solving): the floor the rig is compared with.
add_executable(mwd-bare-relay bare_relay_main.cpp)
target_link_libraries(mwd-bare-relay PRIVATE mwd::idl mwd::service_bus
  fastrtps fastcdr CLI11::CLI11 mwd_version mwd_warnings)

add_library(mwd_latency_support STATIC
  child_process.cpp
  udp_counters.cpp
  latency_stats.cpp
  tool_simulator.cpp
)
target_include_directories(mwd_latency_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mwd_latency_support
  PUBLIC mwd::core mwd::transport mwd::acquisition
  PRIVATE mwd_warnings)

add_executable(mwd-pipeline-latency
  pipeline_latency_main.cpp
  frame_reader.cpp
  latency_options.cpp
  latency_report.cpp
  latency_run.cpp
  latency_services.cpp
)
target_link_libraries(mwd-pipeline-latency PRIVATE mwd_latency_support mwd::service_bus
  mwd::serial_test_support mwd::runtime nlohmann_json::nlohmann_json CLI11::CLI11 mwd_version
  mwd_warnings)
# It starts these from its own directory: building it builds them.
add_dependencies(mwd-pipeline-latency mwd-solver mwd-gateway mwd-acquisition mwd-bare-relay)
