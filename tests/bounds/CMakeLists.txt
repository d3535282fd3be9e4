# tests/bounds - the rigorous rounding-error bounds (oracle/bounds.hpp).
quadcheck_add_test(NAME test_bounds_unit SOURCES unit_test.cpp
                   LIBS quadcheck::oracle LABELS unit)
# Generated vectors: soundness, flips only where at risk, tightness table.
# 100k vectors (~tens of seconds); QUADCHECK_SCALE multiplies the count.
quadcheck_add_test(NAME test_bounds_soundness SOURCES soundness_test.cpp
                   LIBS quadcheck::oracle quadcheck::reports LABELS property)
# The certified checks (the judge's hit errors, check_certified) against the exact ones (a few seconds).
quadcheck_add_test(NAME test_bounds_hit_certified SOURCES hit_certified_test.cpp
                   LIBS quadcheck::oracle quadcheck::vectors LABELS unit)
