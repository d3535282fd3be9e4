// fuzz/fuzz_check.hpp - how a fuzz target reports a failed property.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace quadcheck::fuzz {

// Prints the property and aborts: libFuzzer (and the replay driver's caller)
// sees a crash, and libFuzzer saves the input as crash-<sha1>.
[[noreturn]] inline void fail(const char* target, const std::string& what) {
  std::fprintf(stderr, "\n%s: PROPERTY FAILED: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace quadcheck::fuzz
