# tests/variants - kernel variants: the listing variant is the core, the double
# variant agrees with the oracle, operator counts against a hand count.
quadcheck_add_test(NAME test_variants SOURCES variants_test.cpp LIBS quadcheck::variants LABELS unit)
