# Google Benchmark suites and the pipeline latency tool; how to run them: docs/BENCHMARKS.md.
# The suites' shared reporter (a ratio table after Google Benchmark's own).
add_library(mwd_bench_support INTERFACE)
target_include_directories(mwd_bench_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_bench_support INTERFACE benchmark::benchmark)

add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE mwd::core mwd_bench_support mwd_warnings)

# The pipeline latency tool: real solver and gateway processes beside a bare Fast DDS relay.
if(MWD_BUILD_SERVICES AND MWD_WITH_FASTDDS)
  add_subdirectory(latency)
  add_subdirectory(failover)
endif()

# MCAP file reading and writing (services/lib/mcap).
add_subdirectory(mcap)

# The solution journal's cost on the solver's path (services/solver).
if(MWD_BUILD_SERVICES)
  add_executable(bench_solver_journal solver_journal/bench_solver_journal.cpp)
  target_link_libraries(bench_solver_journal
    PRIVATE mwd::solver mwd::acquisition mwd::transport mwd::runtime mwd_bench_support mwd_warnings)
endif()
