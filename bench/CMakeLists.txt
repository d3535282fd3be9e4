# bench/ - Google Benchmark programs. Run from a Release build:
#   build/release/bench/bench_core --benchmark_counters_tabular=true
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE quadcheck::core benchmark::benchmark quadcheck_warnings)

# The oracle beside the core, per ray-quadric test (docs/oracle.md, "Speed and memory"):
#   build/release/bench/bench_oracle --benchmark_counters_tabular=true
add_executable(bench_oracle bench_oracle.cpp)
target_link_libraries(bench_oracle PRIVATE quadcheck::oracle quadcheck::vectors quadcheck::core
                      benchmark::benchmark quadcheck_warnings)
