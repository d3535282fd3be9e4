# tests/sweep - the stability sweeps: their fitted growth against docs/error-analysis.md.
quadcheck_add_test(NAME test_sweep SOURCES test_sweep.cpp LIBS quadcheck::sweep LABELS unit)
