# MCAP read and write throughput (services/lib/mcap) beside a raw read of the same file.
add_executable(bench_mcap bench_mcap.cpp)
target_link_libraries(bench_mcap PRIVATE mwd::mcap mwd_bench_support mwd_warnings)
