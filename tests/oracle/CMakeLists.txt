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
# Internal pieces of the certified filter against plainer spellings: stage 1
# on SIMD lanes against the scalar sums on every Highway target, the interval
# division (internal headers of oracle/src; ~1 s).
find_package(hwy 1.0 CONFIG REQUIRED)
quadcheck_add_test(NAME test_oracle_filter_internal SOURCES filter_internal_test.cpp
                   LIBS quadcheck::oracle hwy::hwy LABELS unit)
target_include_directories(test_oracle_filter_internal PRIVATE ${PROJECT_SOURCE_DIR}/oracle/src)
