# Google Benchmark suites. Run them with bench/run_benchmarks.sh (docs/BENCHMARKS.md).
add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE mwd::core benchmark::benchmark mwd_warnings)
