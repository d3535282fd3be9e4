# fuzz/ - fuzz targets (docs/fuzzing.md). Built in every build: with libFuzzer
# under the `fuzz` preset (clang, QUADCHECK_BUILD_FUZZ=ON), with the replay
# driver otherwise. Each seed corpus in corpus/<name>/ replays as the ctest
# test fuzz_replay_<name> (labels fuzz and unit).
# The oracle's exhaustive inverse-sqrt check, on which clang 14 crashes, is
# a library of its own (quadcheck::oracle_invsqrt, oracle/CMakeLists.txt):
# the fuzzers link quadcheck::oracle with every compiler.
set(_fuzz_oracle quadcheck::oracle)

quadcheck_add_fuzzer(vector_reader fuzz_vector_reader.cpp LIBS quadcheck::vectors)
quadcheck_add_fuzzer(kernel_diff fuzz_kernel_diff.cpp
                     LIBS quadcheck::core quadcheck::vectors quadcheck::listing_int32 quadcheck::listing_lp64)
quadcheck_add_fuzzer(oracle_judge fuzz_oracle_judge.cpp LIBS ${_fuzz_oracle} quadcheck::vectors quadcheck::core)
quadcheck_add_fuzzer(profile_spec fuzz_profile_spec.cpp LIBS quadcheck::core)
quadcheck_add_fuzzer(batch_diff fuzz_batch_diff.cpp LIBS quadcheck::core_batch quadcheck::vectors)
# Planted failures for the test of the nightly job (not fuzzed nightly).
quadcheck_add_fuzzer(nightly_selftest fuzz_nightly_selftest.cpp)

# The nightly job on a tiny budget, with a kill -9 and a rerun (needs the
# libFuzzer build and the fuzz-fast one: ctest --preset fuzz -L nightly-fuzz).
if(QUADCHECK_LIBFUZZER)
  set(QUADCHECK_FUZZ_FAST_DIR ${PROJECT_SOURCE_DIR}/build/fuzz-fast CACHE PATH
      "the fuzz-fast build (no ASan) that the nightly job's test fuzzes on")
  add_test(NAME fuzz_nightly_script
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nightly_test.sh ${PROJECT_BINARY_DIR} ${QUADCHECK_FUZZ_FAST_DIR})
  set_tests_properties(fuzz_nightly_script PROPERTIES LABELS "fuzz;nightly;nightly-fuzz" TIMEOUT 900)
endif()
# fuzz_mutator.hpp outside libFuzzer: the error-magnitude features' helpers
# against plain spellings, and the mutator's promise (mutants decode to the
# vectors they encode, within max_size).
quadcheck_add_test(NAME test_fuzz_features SOURCES mutator_test.cpp
                   LIBS quadcheck::vectors quadcheck::core LABELS unit)
# The reader of the targets' libFuzzer options files (fuzz/<name>.options).
add_test(NAME fuzz_options_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/options_test.sh)
set_tests_properties(fuzz_options_script PROPERTIES LABELS "fuzz;unit" TIMEOUT 60)
# The OSS-Fuzz / ClusterFuzzLite build script run with OSS-Fuzz's variables
# (a full clang ASan build of the fuzzers: several minutes).
add_test(NAME fuzz_ossfuzz_build COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ossfuzz_test.sh)
set_tests_properties(fuzz_ossfuzz_build PROPERTIES LABELS "fuzz;nightly;ossfuzz" TIMEOUT 3600)

# The generator of the seed corpora (a tool, not a test; built on request):
#   cmake --build build/<dir> --target fuzz_make_corpus
#   build/<dir>/fuzz/fuzz_make_corpus fuzz/corpus
add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE ${_fuzz_oracle} quadcheck::vectors quadcheck::core quadcheck_warnings)
