// fuzz/fuzz_nightly_selftest.cpp - a target with planted failures, for the
// test of the nightly job (fuzz/nightly_test.sh); not fuzzed by the nightly
// job itself.
//
// Feeds: the bytes. Asserts (abort on failure), both planted and found by
// libFuzzer in seconds through its comparison feedback:
//  * the input is not "Q" and one more byte or longer (check "planted check A");
//  * the input is not "Z" and one more byte or longer (check "planted check B at <n>",
//    where <n> varies from input to input, so the triage's deduplication
//    has to ignore it);
//  * planted C, seen only under ASan: an input "M" and one more byte or
//    longer reads one byte past a heap copy of itself (a heap-buffer-overflow
//    that a build without ASan runs through silently; the nightly job's ASan
//    replay of a fast build's corpus must find it).
// With QUADCHECK_FUZZ_REPORT=1 every input prints a class, as the oracle
// target does: "planted_<first byte % 3>".
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* e = std::getenv("QUADCHECK_FUZZ_REPORT");
  const int cls = size ? data[0] % 3 : 0;
  if (e && *e == '1') std::fprintf(stderr, "quadcheck-fuzz: class planted_%d\n", cls);
  // One branch per class, so that each class has its own corpus input.
  static volatile int sink = 0;
  if (cls == 0) sink = sink + 1;
  else if (cls == 1) sink = sink + 2;
  else sink = sink + 3;
  if (size >= 2 && data[0] == 'Q') quadcheck::fuzz::fail("fuzz_nightly_selftest", "planted check A");
  if (size >= 2 && data[0] == 'Z')
    quadcheck::fuzz::fail("fuzz_nightly_selftest", "planted check B at " + std::to_string(size));
  if (size >= 2 && data[0] == 'M') {
    const std::unique_ptr<std::uint8_t[]> copy(new std::uint8_t[size]);
    std::memcpy(copy.get(), data, size);
    const std::uint8_t* past = copy.get() + size;
    sink = sink + *past;  // one byte past the end: planted C
  }
  return 0;
}
