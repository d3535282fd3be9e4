# tests/variants - kernel variants: the listing variant is the core, the double
# variant agrees with the oracle, operator counts against a hand count.
quadcheck_add_test(NAME test_variants SOURCES variants_test.cpp LIBS quadcheck::variants quadcheck::gate LABELS unit)
# The command end to end (bench file, table, plots, report) and its bad input.
if(QUADCHECK_BUILD_BENCH)
  add_test(NAME variants_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/variants_cli.sh $<TARGET_FILE:quadcheck>
                   $<TARGET_FILE:bench_variants> ${CMAKE_CURRENT_BINARY_DIR}/variants-cli)
  set_tests_properties(variants_cli PROPERTIES LABELS unit TIMEOUT 180)
endif()
