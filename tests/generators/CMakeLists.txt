# tests/generators - the quadric families, ray kinds and special floats of vectors/.
quadcheck_add_test(NAME test_generators SOURCES generators_test.cpp
                   LIBS quadcheck::vectors LABELS unit)
