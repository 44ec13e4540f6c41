# The failover benchmark: a standby mwd-solver and a primary killed with SIGKILL, cycle after
# cycle; the time until the standby's attitudes arrive. Not a test: docs/BENCHMARKS.md.
add_executable(mwd-failover-bench failover_main.cpp)
target_link_libraries(mwd-failover-bench PRIVATE mwd_latency_support mwd::transport_fastdds
  mwd::runtime CLI11::CLI11 mwd_warnings)
target_compile_definitions(mwd-failover-bench PRIVATE MWD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(mwd-failover-bench mwd-solver)
