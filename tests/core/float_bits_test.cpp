// tests/core: the one home of float encodings (core/float_bits.hpp): the
// ordinal line, step_ulps and ulp_distance with their rule for +-0 and NaN,
// the hit rule, word equality and the table of special values.
#include <gtest/gtest.h>

#include <set>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/kernel.hpp"

namespace core = quadcheck::core;

namespace {

float f(std::uint32_t u) { return core::from_bits(u); }

TEST(FloatBits, OrdinalIsConsecutiveAcrossZeroAndInvertible) {
  EXPECT_EQ(core::ordinal(0x00000000u), 0);
  EXPECT_EQ(core::ordinal(0x80000000u), -1);
  EXPECT_EQ(core::ordinal(0x80000001u), -2);
  EXPECT_EQ(core::ordinal(0x7F800000u), core::kOrdinalInf);
  EXPECT_EQ(core::ordinal(0xFF800000u), core::kOrdinalNegInf);
  for (std::uint32_t u : {0u, 1u, 0x3F800000u, 0x7F7FFFFFu, 0x80000000u, 0x80000001u, 0xFF800000u})
    EXPECT_EQ(core::from_ordinal(core::ordinal(u)), u);
}

TEST(FloatBits, StepUlpsWalksTheOrdinalLine) {
  EXPECT_EQ(core::bits(core::step_ulps(0.0F, -1)), 0x80000000u);
  EXPECT_EQ(core::bits(core::step_ulps(-0.0F, 1)), 0x00000000u);
  EXPECT_EQ(core::bits(core::step_ulps(-0.0F, 0)), 0x80000000u);
  EXPECT_EQ(core::bits(core::step_ulps(0.0F, 1)), 0x00000001u);
  EXPECT_EQ(core::bits(core::step_ulps(1.0F, 1)), 0x3F800001u);
  EXPECT_EQ(core::bits(core::step_ulps(f(0x7F7FFFFFu), 5)), 0x7F800000u);
  EXPECT_EQ(core::bits(core::step_ulps(f(0xFF7FFFFFu), -5)), 0xFF800000u);
  EXPECT_EQ(core::bits(core::step_ulps(f(0x7FC12345u), 3)), 0x7FC12345u);
  EXPECT_EQ(core::bits(core::float_from_fields(true, 0, 1)), 0x80000001u);
}

TEST(FloatBits, UlpDistanceCountsTheZerosAsOnePoint) {
  EXPECT_EQ(core::ulp_distance(0.0F, -0.0F), 0u);
  EXPECT_EQ(core::ulp_distance(f(0x80000001u), 0.0F), 1u);
  EXPECT_EQ(core::ulp_distance(f(0x80000001u), f(0x00000001u)), 2u);
  EXPECT_EQ(core::ulp_distance(1.0F, f(0x3F800002u)), 2u);
  EXPECT_EQ(core::ulp_distance(-1.0F, f(0xBF800003u)), 3u);
  EXPECT_EQ(core::ulp_distance(f(0x7F800000u), f(0x7F7FFFFFu)), 1u);
  EXPECT_EQ(core::ulp_distance(f(0xFF800000u), f(0x7F800000u)), 2u * 0x7F800000u);
  // NaN: both -> 0 whatever the payloads, one -> kNanUlps.
  EXPECT_EQ(core::ulp_distance(f(0x7FC00000u), f(0xFFA5A5A5u)), 0u);
  EXPECT_EQ(core::ulp_distance(f(0x7FC00000u), 1.0F), core::kNanUlps);
  EXPECT_EQ(core::ulp_distance(0.0F, f(0x7F800001u)), core::kNanUlps);
  // Consistent with step_ulps away from zero, where the two lines agree.
  for (std::int64_t k : {1, 7, 1000})
    EXPECT_EQ(core::ulp_distance(1.5F, core::step_ulps(1.5F, k)), static_cast<std::uint64_t>(k));
}

TEST(FloatBits, HitRuleAndWordEquality) {
  core::Words8 w{};
  EXPECT_TRUE(core::is_hit(w));
  w[0] = -1.0F;
  EXPECT_FALSE(core::is_hit(w));
  w[0] = f(0xBF800001u);  // a neighbour of -1 is a hit
  EXPECT_TRUE(core::is_hit(w));
  core::Output o;
  o.words = w;
  EXPECT_EQ(o.hit(), core::is_hit(w));

  core::Words8 a{}, b{};
  EXPECT_TRUE(core::same_words(a, b));
  b[3] = -0.0F;
  EXPECT_FALSE(core::same_words(a, b));  // -0 differs from +0
  a[3] = -0.0F;
  a[5] = b[5] = f(0x7FC00000u);
  EXPECT_TRUE(core::same_words(a, b));
  b[5] = f(0x7FC00001u);
  EXPECT_FALSE(core::same_words(a, b));  // a NaN equals only the same encoding
}

TEST(FloatBits, SpecialValuesAreDistinctAndTheClassesComeFirst) {
  std::set<std::uint32_t> seen;
  for (const auto& s : core::special_floats()) {
    EXPECT_TRUE(seen.insert(s.bits).second) << s.what;
    EXPECT_FALSE(s.what.empty());
  }
  const auto cls = core::float_class_specials();
  ASSERT_LT(cls.size(), core::special_floats().size());
  EXPECT_EQ(cls.data(), core::special_floats().data());
  bool zero = false, sub = false, inf = false, nan = false, snan = false;
  for (const auto& s : cls) {
    zero |= (s.bits & ~core::kSignBit) == 0;
    sub |= core::is_subnormal_bits(s.bits);
    inf |= (s.bits & ~core::kSignBit) == core::kExpMask;
    nan |= core::is_nan_bits(s.bits) && (s.bits & core::kQuietBit);
    snan |= core::is_nan_bits(s.bits) && !(s.bits & core::kQuietBit);
  }
  EXPECT_TRUE(zero && sub && inf && nan && snan);
}

}  // namespace
