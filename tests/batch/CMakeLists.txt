# The batch core against the scalar model, word for word (label unit):
# the default vector set under every profile corner on every SIMD target
# compiled in and supported by this CPU, both batch paths, --threads.
quadcheck_add_test(NAME batch_unit_tests
  SOURCES batch_test.cpp
  LIBS quadcheck::core_batch quadcheck::vectors
  LABELS unit)
