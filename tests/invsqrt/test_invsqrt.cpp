// Tests of the exhaustive inverse-square-root check (oracle/invsqrt_check) and
// of the model it drives. Floats are compared by encoding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/invsqrt.hpp"
#include "quadcheck/oracle/invsqrt_check.hpp"

namespace {

namespace iv = quadcheck::oracle::invsqrt;
namespace core = quadcheck::core;
using core::NanMode;
using core::Subnormals;

constexpr iv::ProfileId kInt32Ieee{iv::Read::kInt32, Subnormals::kIeee};
constexpr iv::ProfileId kOddIeee{iv::Read::kLp64Odd, Subnormals::kIeee};

std::uint32_t run(iv::ProfileId p, std::uint32_t x, NanMode nan = NanMode::kX86) {
  return core::bits(iv::eval(p, nan, core::from_bits(x)));
}

std::vector<iv::ProfileId> all_profiles() {
  std::vector<iv::ProfileId> v;
  for (iv::Read r : {iv::Read::kInt32, iv::Read::kLp64Even, iv::Read::kLp64Odd})
    for (Subnormals s : {Subnormals::kIeee, Subnormals::kFlushToZero}) v.push_back({r, s});
  return v;
}

// Deterministic sample: specials, then a 64-bit LCG's high words.
std::vector<std::uint32_t> sample(std::size_t n) {
  std::vector<std::uint32_t> v{0x00000000u, 0x80000000u, 0x00000001u, 0x007FFFFFu, 0x00800000u,
                               0x00800001u, 0x3F800000u, 0x40800000u, 0x7F7FFFFFu, 0x7F800000u,
                               0xFF800000u, 0x7FC00000u, 0x7F800001u, 0xFFC00000u, 0x80000001u,
                               0xBF800000u, 0xBE6EB3BEu, 0x3F58066Eu, 0x3F6EB3C0u};
  std::uint64_t s = 0x9E3779B97F4A7C15ull;
  while (v.size() < n) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    v.push_back(static_cast<std::uint32_t>(s >> 32));
  }
  return v;
}

// n = 1.0 (0x3F800000), derived by hand:
//  estimate 0x5F3759DF - (0x3F800000 >> 1) = 0x5F3759DF - 0x1FC00000 = 0x3F7759DF
//    = 16210399 * 2^-24 (significand 0xF759DF with the hidden bit).
//  n * 0.5 = 0.5; t1 = 0.5 * y0 = 16210399 * 2^-25 exactly (0x3EF759DF).
//  t1 * y0 = 16210399^2 * 2^-49 = 262777035739201 * 2^-49, a 48-bit integer:
//    262777035739201 = 15662731 * 2^24 + 14602305, remainder above 2^23, so it
//    rounds up to 15662732 * 2^-25 = 0x3EEEFE8C (~0.46678579).
//  1.5 - t2 = (3 * 2^24 - 15662732) * 2^-25 = 34668916 * 2^-25 = 8667229 * 2^-23,
//    exact: 0x3F84405D (~1.03321421).
//  y0 * f = 16210399 * 8667229 * 2^-47 = 140499240314371 * 2^-47 (47 bits):
//    = 16748814 * 2^23 + 5203459, remainder above 2^22: rounds up to
//    16748815 * 2^-24 = 0x3F7F910F (~0.998307168).
TEST(InvSqrtHand, OneIsDerivedByHand) {
  EXPECT_EQ(core::invsqrt_estimate_bits(0x3F800000u, core::InvSqrtRead::kInt32, 0), 0x3F7759DFu);
  const auto tr = core::inv_sqrt_traced<core::Arith<Subnormals::kIeee, NanMode::kX86>>(
      1.0F, core::InvSqrtRead::kInt32, 0);
  EXPECT_EQ(core::bits(tr.estimate), 0x3F7759DFu);
  EXPECT_EQ(core::bits(tr.result), 0x3F7F910Fu);
  for (auto p : all_profiles())
    EXPECT_EQ(run(p, 0x3F800000u), p.read == iv::Read::kLp64Odd ? 0xBF7F910Fu : 0x3F7F910Fu)
        << iv::profile_label(p);
}

// n = 4.0 (0x40800000): estimate 0x5F3759DF - 0x20400000 = 0x3EF759DF = y0(1)/2,
// n * 0.5 = 2, t1 = 2 * y0 = 0x3F7759DF, and from there t2 and f are those of
// n = 1; y = y0 * f is half of y(1): 0x3EFF910F.
TEST(InvSqrtHand, FourIsHalfOfOne) {
  EXPECT_EQ(core::invsqrt_estimate_bits(0x40800000u, core::InvSqrtRead::kInt32, 0), 0x3EF759DFu);
  for (auto p : all_profiles())
    EXPECT_EQ(run(p, 0x40800000u), p.read == iv::Read::kLp64Odd ? 0xBEFF910Fu : 0x3EFF910Fu);
}

// +inf: estimate 0x5F3759DF - 0x3FC00000 = 0x1F7759DF (tiny positive); n*0.5 = inf,
// t1 = t2 = inf, f = 1.5 - inf = -inf, y = y0 * -inf = -inf. With the odd word the
// estimate is negative and the signs flip: +inf.
TEST(InvSqrtHand, PlusInfinity) {
  for (auto p : all_profiles())
    EXPECT_EQ(run(p, 0x7F800000u), p.read == iv::Read::kLp64Odd ? 0x7F800000u : 0xFF800000u);
}

// +0: estimate = the magic itself, 12016095 * 2^40 (~1.32e19); t1 = t2 = 0,
// f = 1.5, y = 1.5 * y0 = 36048285 * 2^39 = (9012071 + 1/4) * 2^41, rounds down to
// 9012071 * 2^41 = 0x5F898367 (~1.98e19), a huge finite value instead of +inf.
TEST(InvSqrtHand, PlusZeroGivesHugeFinite) {
  EXPECT_EQ(run(kInt32Ieee, 0x00000000u), 0x5F898367u);
  EXPECT_EQ(run({iv::Read::kInt32, Subnormals::kFlushToZero}, 0x00000000u), 0x5F898367u);
  EXPECT_EQ(run(kOddIeee, 0x00000000u), 0xDF898367u);
}

TEST(InvSqrtSampled, RelativeErrorBoundsInt32) {
  // The field notes say "always below the true value"; that holds for the
  // exact Newton step, not for the float one: the sweep finds y above
  // 1/sqrt(x) by up to 1.35e-7 (x = 0x3F58066E, checked exactly below). So the
  // upper bound here is 1.4e-7, not 0.
  for (std::uint32_t u : sample(1u << 21)) {
    if (iv::classify_input(u) != iv::InClass::kPosNormal) continue;
    for (Subnormals s : {Subnormals::kIeee, Subnormals::kFlushToZero}) {
      if (s == Subnormals::kFlushToZero && u < 0x01000000u) continue;  // half_n flushed
      const float x = core::from_bits(u);
      const float y = iv::eval({iv::Read::kInt32, s}, NanMode::kX86, x);
      const double r = static_cast<double>(y) * std::sqrt(static_cast<double>(x)) - 1.0;
      ASSERT_GT(r, -1.76e-3) << std::hex << u;
      ASSERT_LE(r, 1.4e-7) << std::hex << u;
    }
  }
}

TEST(InvSqrtSampled, AboveTheTrueValueExactly) {
  const float x = core::from_bits(0x3F58066Eu);
  const float y = iv::eval(kInt32Ieee, NanMode::kX86, x);
  const iv::ExactErr e = iv::exact_rel_err(x, y);
  EXPECT_GT(e.value, 1.3e-7);
  EXPECT_LT(e.value, 1.4e-7);
  // Scale invariance: x * 4^-8 gives y * 2^8 and the same error.
  const float x2 = core::from_bits(0x3F58066Eu - (16u << 23));
  EXPECT_EQ(core::bits(iv::eval(kInt32Ieee, NanMode::kX86, x2)), core::bits(y) + (8u << 23));
}

TEST(InvSqrtSampled, OddIsNegatedEvenAndInt32IsLp64BySign) {
  for (std::uint32_t u : sample(1u << 20)) {
    for (Subnormals s : {Subnormals::kIeee, Subnormals::kFlushToZero}) {
      for (NanMode nm : {NanMode::kX86, NanMode::kCanonical}) {
        const std::uint32_t even = run({iv::Read::kLp64Even, s}, u, nm);
        const std::uint32_t odd = run({iv::Read::kLp64Odd, s}, u, nm);
        const std::uint32_t i32 = run({iv::Read::kInt32, s}, u, nm);
        if (core::is_nan_bits(even)) {
          ASSERT_TRUE(core::is_nan_bits(odd)) << std::hex << u;
        } else {
          ASSERT_EQ(odd, even ^ core::kSignBit) << std::hex << u;
        }
        ASSERT_EQ(i32, (u >> 31) ? odd : even) << std::hex << u;
      }
      // nan=canonical is nan=x86 with every NaN replaced by 0x7FC00000.
      for (iv::Read r : {iv::Read::kInt32, iv::Read::kLp64Even, iv::Read::kLp64Odd}) {
        const std::uint32_t a = run({r, s}, u, NanMode::kX86), c = run({r, s}, u, NanMode::kCanonical);
        ASSERT_EQ(c, core::is_nan_bits(a) ? core::kCanonicalNan : a) << std::hex << u;
      }
    }
  }
}

// The fact `quadcheck invsqrt` accounts NaN rows by (Worker::nan_row), on
// every NaN encoding (2^24 - 2) under the six profiles: x86 NaN rule, the
// input quieted; canonical rule, the canonical NaN.
TEST(InvSqrtNan, NanInputsGiveTheQuietInputOrTheCanonicalNan) {
  std::uint64_t checked = 0;
  for (const iv::ProfileId& p : all_profiles())
    for (std::uint32_t sign : {0u, core::kSignBit})
      for (std::uint32_t m = 1; m <= 0x007FFFFFu; ++m) {
        const std::uint32_t x = sign | 0x7F800000u | m;
        const std::uint32_t y = run(p, x), yc = run(p, x, NanMode::kCanonical);
        if (y != (x | core::kQuietBit) || yc != core::kCanonicalNan)
          FAIL() << "input " << std::hex << x << ": " << y << " (x86) " << yc << " (canonical), profile "
                 << static_cast<int>(p.read) << "/" << static_cast<int>(p.sub);
        ++checked;
      }
  EXPECT_EQ(checked, 6u * 2u * 0x007FFFFFu);
}

TEST(InvSqrtSampled, FtzSubnormalInputs) {
  // Under sub=ftz, n * 0.5 of a subnormal n is flushed to zero, so t1 = t2 = 0,
  // f = 1.5 and y = y0 * 1.5 (y0 the estimate, a normal around 1.3e19).
  const core::Profile ftz = iv::to_core_profile({iv::Read::kInt32, Subnormals::kFlushToZero});
  for (std::uint32_t u : sample(1u << 18)) {
    const std::uint32_t sub = (u & 0x807FFFFFu) | 1u;  // a subnormal of either sign
    const float y0 = core::from_bits(core::invsqrt_estimate_bits(sub, ftz.read, 0));
    const float expect = y0 * 1.5F;
    ASSERT_EQ(run({iv::Read::kInt32, Subnormals::kFlushToZero}, sub), core::bits(expect)) << std::hex << sub;
  }
  // Under sub=ieee, the largest subnormal is not flushed and the result differs
  // (for 2^-149, n * 0.5 = 2^-150 rounds to 0 even under ieee: same result).
  EXPECT_NE(run(kInt32Ieee, 0x007FFFFFu), run({iv::Read::kInt32, Subnormals::kFlushToZero}, 0x007FFFFFu));
  EXPECT_EQ(run(kInt32Ieee, 0x00000001u), run({iv::Read::kInt32, Subnormals::kFlushToZero}, 0x00000001u));
}

// The driver on a sub-range against a naive loop over the same inputs.
void compare_with_naive(std::uint32_t begin, std::uint32_t end, bool full) {
  iv::SweepOptions o;
  o.begin = begin;
  o.end = end;
  o.threads = 2;
  o.evaluate_odd = full;
  const iv::SweepResult r = iv::sweep(o);
  for (auto p : all_profiles()) {
    const iv::ProfileResult& pr = r.at(p.read, p.sub);
    std::array<std::array<std::uint64_t, iv::kOutClasses>, iv::kInClasses> counts{};
    double mn = INFINITY, mx = -INFINITY;
    std::uint32_t mn_in = 0, mx_in = 0;
    for (std::uint64_t w = begin; w < end; ++w) {
      const auto u = static_cast<std::uint32_t>(w);
      const float x = core::from_bits(u);
      const float y = iv::eval(p, NanMode::kX86, x);
      const auto c = iv::classify_input(u);
      ++counts[static_cast<int>(c)][static_cast<int>(iv::classify_output(core::bits(y)))];
      if (c != iv::InClass::kPosNormal || std::isnan(y)) continue;
      const double e = static_cast<double>(y) * std::sqrt(static_cast<double>(x)) - 1.0;
      if (e < mn) { mn = e; mn_in = u; }
      if (e > mx) { mx = e; mx_in = u; }
    }
    for (int c = 0; c < iv::kInClasses; ++c)
      for (int k = 0; k < iv::kOutClasses; ++k)
        ASSERT_EQ(pr.cells[c][k].count, counts[c][k]) << iv::profile_label(p) << " " << c << " " << k;
    if (mn_in == 0 && mx_in == 0) continue;
    // Ties between distinct inputs are not expected on a range this small.
    EXPECT_EQ(pr.pos_normal.min.input, mn_in) << iv::profile_label(p);
    EXPECT_EQ(pr.pos_normal.max.input, mx_in) << iv::profile_label(p);
    EXPECT_EQ(pr.pos_normal.min.rel_err_double, mn);
    EXPECT_EQ(pr.pos_normal.max.rel_err_double, mx);
    EXPECT_NEAR(pr.pos_normal.min.rel_err, mn, 1e-15);
  }
  EXPECT_EQ(r.int32_identity_mismatches, 0u);
  EXPECT_EQ(r.negation[0].other, 0u);
  EXPECT_EQ(r.negation[1].other, 0u);
}

TEST(InvSqrtDriver, MatchesNaiveLoopAcrossBinades) { compare_with_naive(0x3F7F0000u, 0x3F810000u, false); }
TEST(InvSqrtDriver, MatchesNaiveLoopFull) { compare_with_naive(0x3F6E0000u, 0x3F700000u, true); }
TEST(InvSqrtDriver, MatchesNaiveLoopNegativeAndNan) { compare_with_naive(0xFF7F8000u, 0xFF808000u, true); }
TEST(InvSqrtDriver, MatchesNaiveLoopSmallestNormals) { compare_with_naive(0x007F8000u, 0x00808000u, false); }

}  // namespace
