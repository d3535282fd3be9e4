# bench/ - Google Benchmark programs. Run from a Release build:
#   build/release/bench/bench_core --benchmark_counters_tabular=true
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE quadcheck::core benchmark::benchmark quadcheck_warnings)
