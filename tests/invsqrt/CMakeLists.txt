# Fast inverse square root (calcInvSqRoot): hand-derived values, sampled
# properties, and the exhaustive driver against a naive loop on sub-ranges.
quadcheck_add_test(NAME test_invsqrt SOURCES test_invsqrt.cpp LIBS quadcheck::oracle_invsqrt LABELS unit tsan)
