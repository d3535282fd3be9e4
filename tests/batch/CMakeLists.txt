# The batch core against the scalar model, word for word (label unit):
# the default vector set under every profile corner on every SIMD target
# compiled in and supported by this CPU, both batch paths, --threads.
quadcheck_add_test(NAME batch_unit_tests
  SOURCES batch_test.cpp
  LIBS quadcheck::core_batch quadcheck::vectors
  LABELS unit)

# quadcheck eval --engine batch|scalar, --threads: byte-identical result files.
quadcheck_add_test(NAME batch_eval_cli_tests
  SOURCES eval_cli_test.cpp
  LIBS quadcheck::vectors
  LABELS unit)
target_compile_definitions(batch_eval_cli_tests PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>")
add_dependencies(batch_eval_cli_tests quadcheck)
