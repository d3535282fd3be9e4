// calcInvSqRoot under each reading of `long i = *(long *)&y`, derived by hand.
//
//   32-bit: i >> 1 is an arithmetic shift: bits (F >> 1) | (F & 0x80000000).
//   LP64:   bits 0-31 of i >> 1 are (F >> 1) | ((beyond & 1) << 31).
//   y0 = 0x5F3759DF - that (mod 2^32), then one Newton step.
#include <cstdint>
#include <limits>

#include "support.hpp"

namespace {

using namespace qc_test;
using core::InvSqrtRead;
using Ieee = core::Arith<core::Subnormals::kIeee, core::NanMode::kX86>;
using IeeeCanon = core::Arith<core::Subnormals::kIeee, core::NanMode::kCanonical>;

TEST(CoreInvSqrt, EstimateBitsByReading) {
  // F = 1.0f = 0x3F800000: F >> 1 = 0x1FC00000.
  EXPECT_EQ(core::invsqrt_estimate_bits(0x3F800000u, InvSqrtRead::kInt32, 0), 0x3F7759DFu);
  EXPECT_EQ(core::invsqrt_estimate_bits(0x3F800000u, InvSqrtRead::kLp64, 0), 0x3F7759DFu);
  // odd beyond: 0x5F3759DF - 0x9FC00000 = -0x40885621 = 0xBF7759DF (mod 2^32), -y0
  EXPECT_EQ(core::invsqrt_estimate_bits(0x3F800000u, InvSqrtRead::kLp64, 1), 0xBF7759DFu);
  // F = 0xFFC00000 (a negative NaN), the 32-bit read: i < 0,
  //   i >> 1 = 0xFFE00000, 0x5F3759DF - 0xFFE00000 = 0x5F3759DF + 0x00200000 = 0x5F5759DF.
  EXPECT_EQ(core::invsqrt_estimate_bits(0xFFC00000u, InvSqrtRead::kInt32, 0), 0x5F5759DFu);
  EXPECT_EQ(core::invsqrt_estimate_bits(0xFFC00000u, InvSqrtRead::kInt32, 1), 0x5F5759DFu);
  // LP64, even: the sign bit of F lands in bit 30 only: 0x7FE00000,
  //   0x5F3759DF - 0x7FE00000 = -0x20A8A621 = 0xDF5759DF; odd: as the 32-bit read.
  EXPECT_EQ(core::invsqrt_estimate_bits(0xFFC00000u, InvSqrtRead::kLp64, 0), 0xDF5759DFu);
  EXPECT_EQ(core::invsqrt_estimate_bits(0xFFC00000u, InvSqrtRead::kLp64, 1), 0x5F5759DFu);
  // +inf: F >> 1 = 0x3FC00000, 0x5F3759DF - 0x3FC00000 = 0x1F7759DF; odd: 0x9F7759DF.
  EXPECT_EQ(core::invsqrt_estimate_bits(0x7F800000u, InvSqrtRead::kInt32, 0), 0x1F7759DFu);
  EXPECT_EQ(core::invsqrt_estimate_bits(0x7F800000u, InvSqrtRead::kLp64, 3), 0x9F7759DFu);
  // Only bit 0 of beyond: every even word equals 0, every odd word equals 1.
  for (std::uint32_t f : {0x3F800000u, 0x00000001u, 0x7F7FFFFFu, 0xBF800000u, 0x7FC00000u}) {
    const auto even = core::invsqrt_estimate_bits(f, InvSqrtRead::kLp64, 0);
    const auto odd = core::invsqrt_estimate_bits(f, InvSqrtRead::kLp64, 1);
    EXPECT_EQ(odd, even ^ 0x80000000u) << std::hex << f;  // bit 31 of the subtrahend flips bit 31
    for (std::uint32_t beyond : {2u, 4u, 0x80000000u, 0xFFFFFFFEu, 0x12345678u})
      EXPECT_EQ(core::invsqrt_estimate_bits(f, InvSqrtRead::kLp64, beyond), even);
    for (std::uint32_t beyond : {3u, 5u, 0x80000001u, 0xFFFFFFFFu, 0xDEADBEEFu})
      EXPECT_EQ(core::invsqrt_estimate_bits(f, InvSqrtRead::kLp64, beyond), odd);
  }
}

// calcInvSqRoot(1): the steps in support.hpp (kR1). An odd beyond word gives
// y0 = -0x3F7759DF's value; (n*0.5)*y0 = -0x3EF759DF, *y0 = +0x3EEEFE8C, the
// factor 0x3F84405D, y0 * factor = -kR1.
TEST(CoreInvSqrt, OneNewtonStep) {
  auto r = core::inv_sqrt_traced<Ieee>(1.0F, InvSqrtRead::kInt32, 0);
  EXPECT_BITS(r.estimate, 0x3F7759DFu);
  EXPECT_BITS(r.result, kR1);
  r = core::inv_sqrt_traced<Ieee>(1.0F, InvSqrtRead::kLp64, 1);
  EXPECT_BITS(r.estimate, 0xBF7759DFu);
  EXPECT_BITS(r.result, kMinusR1);
  // 4^k scaling (support.hpp): 4 -> kR1 / 2, 2^-40 -> kR1 * 2^20.
  EXPECT_BITS(core::inv_sqrt<Ieee>(4.0F, InvSqrtRead::kInt32, 0), kR1 - (1u << 23));
  EXPECT_BITS(core::inv_sqrt<Ieee>(0x1p-40F, InvSqrtRead::kInt32, 0), kR1 + (20u << 23));
  EXPECT_BITS(core::inv_sqrt<Ieee>(0.25F, InvSqrtRead::kInt32, 0), kR1 + (1u << 23));
}

// +inf: y0 = 0x1F7759DF > 0, inf*0.5 = inf, inf*y0*y0 = inf, 1.5 - inf = -inf,
// y0 * -inf = -inf; odd: y0 < 0, inf*y0 = -inf, -inf*y0 = inf, 1.5 - inf = -inf,
// y0 * -inf = +inf.
TEST(CoreInvSqrt, Infinity) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_BITS(core::inv_sqrt<Ieee>(inf, InvSqrtRead::kInt32, 0), 0xFF800000u);
  EXPECT_BITS(core::inv_sqrt<Ieee>(inf, InvSqrtRead::kLp64, 1), 0x7F800000u);
}

// NaN input: n*0.5 is the first NaN operand, quieted (x86); each later step
// has that NaN as an operand and passes it on (1.5 - NaN: the NaN is the second
// operand, the first is not a NaN). Canonical: 0x7FC00000.
TEST(CoreInvSqrt, NaNByEncoding) {
  EXPECT_BITS(core::inv_sqrt<Ieee>(core::from_bits(0xFFC00000u), InvSqrtRead::kInt32, 0), 0xFFC00000u);
  // a signalling NaN is quieted: 0x7FA00001 | 0x00400000 = 0x7FE00001
  EXPECT_BITS(core::inv_sqrt<Ieee>(core::from_bits(0x7FA00001u), InvSqrtRead::kInt32, 0), 0x7FE00001u);
  EXPECT_BITS(core::inv_sqrt<Ieee>(core::from_bits(0x7FC12345u), InvSqrtRead::kLp64, 1), 0x7FC12345u);
  EXPECT_BITS(core::inv_sqrt<IeeeCanon>(core::from_bits(0xFFC00000u), InvSqrtRead::kInt32, 0), 0x7FC00000u);
  EXPECT_BITS(core::inv_sqrt<IeeeCanon>(core::from_bits(0x7FA00001u), InvSqrtRead::kLp64, 0), 0x7FC00000u);
}

}  // namespace
