// Bit-pattern text: only the exact "0x" + 8 hex digits form is accepted;
// every one of the 2^32 encodings round-trips (test_bits_exhaustive.cpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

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
