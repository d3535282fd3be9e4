# bench/ - Google Benchmark programs. Run from a Release build:
#   build/release/bench/bench_core --benchmark_counters_tabular=true
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE quadcheck::core benchmark::benchmark quadcheck_warnings)

# The oracle beside the core, per ray-quadric test (docs/oracle.md, "Speed and memory"):
#   build/release/bench/bench_oracle --benchmark_counters_tabular=true
add_executable(bench_oracle bench_oracle.cpp)
target_link_libraries(bench_oracle PRIVATE quadcheck::oracle quadcheck::vectors quadcheck::core
                      benchmark::benchmark quadcheck_warnings)

# The paper's listing at -O2 (the intended 32-bit read, as listing_int32.cpp
# builds it for hw/), for BM_Listing50 in bench_core: the plain C loop the
# model is measured against. One rounding per operation, as everywhere.
add_library(bench_listing_o2 STATIC ${PROJECT_SOURCE_DIR}/hw/kernel/listing_int32.cpp)
target_compile_definitions(bench_listing_o2 PRIVATE
  dma_master_test=bench_listing_o2 calcInvSqRoot=bench_listing_o2_invsqrt)
target_compile_options(bench_listing_o2 PRIVATE -O2 -ffp-contract=off -fno-fast-math -fno-sanitize=all -w)
target_include_directories(bench_listing_o2 PRIVATE ${PROJECT_SOURCE_DIR}/hw/kernel)
set_target_properties(bench_listing_o2 PROPERTIES CXX_STANDARD 20 CXX_EXTENSIONS OFF)
target_link_libraries(bench_core PRIVATE quadcheck::core_batch bench_listing_o2)

# Kernel variants, time per test on the sets of `quadcheck variants`
# (docs/variants.md): BM_Variant/<variant>/<set>.
add_executable(bench_variants bench_variants.cpp)
target_link_libraries(bench_variants PRIVATE quadcheck::variants benchmark::benchmark quadcheck_warnings)

# Every benchmark program, for builds that want them without the tests
# (scripts/test.sh builds them with clang).
add_custom_target(quadcheck_benches)
add_dependencies(quadcheck_benches bench_core bench_oracle bench_variants)

# scripts/bench-min.sh (least and median of rows run round-robin) on bench_core.
add_test(NAME bench_min_script
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_min_test.sh ${PROJECT_SOURCE_DIR}/scripts/bench-min.sh
                 $<TARGET_FILE:bench_core>)
set_tests_properties(bench_min_script PROPERTIES LABELS unit TIMEOUT 120)
