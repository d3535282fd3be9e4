# tests/oracle - the exact references, the taxonomy, the certified filter.
quadcheck_add_test(NAME test_oracle_taxonomy SOURCES taxonomy_test.cpp
                   LIBS quadcheck::oracle LABELS unit)
quadcheck_add_test(NAME test_oracle_metrics SOURCES metrics_test.cpp
                   LIBS quadcheck::oracle LABELS unit)
quadcheck_add_test(NAME test_oracle_rounding SOURCES rounding_test.cpp
                   LIBS quadcheck::oracle LABELS unit)
# >= 1M generated vectors: filter vs exact path. QUADCHECK_SCALE multiplies the count.
quadcheck_add_test(NAME test_oracle_agreement SOURCES agreement_test.cpp
                   LIBS quadcheck::oracle LABELS property)
