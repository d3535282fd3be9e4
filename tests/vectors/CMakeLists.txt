# Tests of the vector/result file format, the generators and the gen/eval commands.
find_package(Threads REQUIRED)
quadcheck_add_test(NAME test_vectors_bits
  SOURCES test_bits.cpp
  LIBS quadcheck::vectors
  LABELS unit)
quadcheck_add_test(NAME test_vectors_bits_exhaustive
  SOURCES test_bits_exhaustive.cpp
  LIBS quadcheck::vectors Threads::Threads
  LABELS unit exhaustive)
# The exhaustive 2^32 round-trip is the one hot loop: optimise it in every build type.
target_compile_options(test_vectors_bits_exhaustive PRIVATE -O2)

quadcheck_add_test(NAME test_vectors_format
  SOURCES test_format.cpp test_bad_input.cpp test_io.cpp
  LIBS quadcheck::vectors
  LABELS unit)

quadcheck_add_test(NAME test_vectors_gen
  SOURCES test_gen.cpp
  LIBS quadcheck::vectors
  LABELS unit)

quadcheck_add_test(NAME test_vectors_cli
  SOURCES test_cli.cpp
  LIBS quadcheck::vectors
  LABELS unit)
target_compile_definitions(test_vectors_cli PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>")
add_dependencies(test_vectors_cli quadcheck)

quadcheck_add_test(NAME test_vectors_from_bytes
  SOURCES test_from_bytes.cpp
  LIBS quadcheck::vectors
  LABELS unit)
