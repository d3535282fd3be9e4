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

# The generator of the seed corpora (a tool, not a test; built on request):
#   cmake --build build/<dir> --target fuzz_make_corpus
#   build/<dir>/fuzz/fuzz_make_corpus fuzz/corpus
add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE ${_fuzz_oracle} quadcheck::vectors quadcheck::core quadcheck_warnings)
