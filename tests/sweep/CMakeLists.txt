# tests/sweep - the stability sweeps: their fitted growth against docs/error-analysis.md.
quadcheck_add_test(NAME test_sweep SOURCES test_sweep.cpp LIBS quadcheck::sweep LABELS unit)
# The command end to end: table, JSON and its matplotlib plot.
add_test(NAME sweep_cli
         COMMAND bash -c "rm -rf \"$1\" && \"$0\" sweep --kind grazing --per-point 20 --out-dir \"$1\" | grep -q 'fitted slope' && test -s \"$1/sweep-grazing.json\" && test -s \"$1/sweep-grazing.png\""
                 $<TARGET_FILE:quadcheck> ${CMAKE_CURRENT_BINARY_DIR}/sweep-cli)
set_tests_properties(sweep_cli PROPERTIES LABELS unit TIMEOUT 120)
