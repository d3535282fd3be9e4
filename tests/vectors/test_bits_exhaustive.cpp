// Bit-pattern text: every one of the 2^32 encodings round-trips (label
// exhaustive: the sanitizer run leaves it to the release build and the
// nightly job, docs/builds.md).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "quadcheck/vectors/io.hpp"

namespace qv = quadcheck::vectors;

// All 2^32 patterns, split across two threads. A mismatch is recorded (first
// one) rather than asserted inside the loop.
TEST(Bits, EveryPatternRoundTrips) {
  constexpr unsigned kThreads = 2;
  std::atomic<std::uint64_t> failures{0};
  std::atomic<std::uint64_t> first_bad{~std::uint64_t{0}};
  auto work = [&](std::uint64_t lo, std::uint64_t hi) {
    char buf[qv::kBitsTextSize];
    std::uint64_t bad = 0;
    for (std::uint64_t x = lo; x < hi; ++x) {
      const auto u = static_cast<std::uint32_t>(x);
      qv::format_bits_to(u, buf);
      const auto back = qv::parse_bits(std::string_view(buf, sizeof buf));
      if (!back || *back != u) {
        if (bad++ == 0) {
          std::uint64_t cur = first_bad.load();
          while (x < cur && !first_bad.compare_exchange_weak(cur, x)) {
          }
        }
      }
    }
    failures += bad;
  };
  std::vector<std::thread> threads;
  const std::uint64_t total = std::uint64_t{1} << 32;
  for (unsigned t = 0; t < kThreads; ++t)
    threads.emplace_back(work, total * t / kThreads, total * (t + 1) / kThreads);
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0u) << "first bad pattern: " << qv::format_bits(static_cast<std::uint32_t>(first_bad.load()));
}
