// Bit-pattern text: every one of the 2^32 encodings round-trips, and only
// the exact "0x" + 8 hex digits form is accepted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "quadcheck/vectors/io.hpp"

namespace qv = quadcheck::vectors;

TEST(Bits, FormatsUpperCaseWithPrefix) {
  EXPECT_EQ(qv::format_bits(0x3F800000u), "0x3F800000");
  EXPECT_EQ(qv::format_bits(0u), "0x00000000");
  EXPECT_EQ(qv::format_bits(0xFFFFFFFFu), "0xFFFFFFFF");
  EXPECT_EQ(qv::format_bits(0x0123ABCDu), "0x0123ABCD");
}

TEST(Bits, ParsesEitherCase) {
  EXPECT_EQ(qv::parse_bits("0x3F800000"), 0x3F800000u);
  EXPECT_EQ(qv::parse_bits("0X3f800000"), 0x3F800000u);
  EXPECT_EQ(qv::parse_bits("0xabcdef01"), 0xABCDEF01u);
  EXPECT_EQ(qv::parse_bits("0xFFFFFFFF"), 0xFFFFFFFFu);
}

TEST(Bits, RejectsEverythingElse) {
  for (const char* s : {"", "0x", "3F800000", "x3F800000", "0x3F80000", "0x3F8000000", "0x3F80000G",
                        " 0x3F800000", "0x3F800000 ", "-0x3F80000", "+0x3F80000", "0x+3F80000", "0x-3F80000",
                        "0b3F800000", "00x3F80000", "1x3F800000", "0x3F8 0000", "0x3F80000g"}) {
    EXPECT_FALSE(qv::parse_bits(s).has_value()) << '"' << s << '"';
  }
}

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

// Lower-case digits on a stride through the space (every hex digit value in
// every position is reached: the stride is odd and not a multiple of 16).
TEST(Bits, LowerCaseRoundTripsOnAStride) {
  for (std::uint64_t x = 0; x < (std::uint64_t{1} << 32); x += 65521) {
    const auto u = static_cast<std::uint32_t>(x);
    std::string s = qv::format_bits(u);
    for (auto& ch : s)
      if (ch >= 'A' && ch <= 'F') ch = static_cast<char>(ch - 'A' + 'a');
    ASSERT_EQ(qv::parse_bits(s), u) << s;
  }
}
