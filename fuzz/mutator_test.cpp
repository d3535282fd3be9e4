// fuzz/mutator_test.cpp - the error-magnitude features' helpers of
// fuzz_mutator.hpp against their plain spellings: bit_bucket (the bit
// length, from the encoding) against std::ilogb, error_ulps (the ulp from
// the encoding + 1) against std::nextafter, on zeros, subnormals, the
// largest float and a sweep of encodings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fuzz_mutator.hpp"
#include "quadcheck/core/float_bits.hpp"

namespace {

namespace qf = quadcheck::fuzz;

std::size_t bit_bucket_plain(double x) {
  if (!(x >= 0)) return 33;
  if (x < 1) return 0;
  if (x >= 4294967296.0) return 33;
  return static_cast<std::size_t>(std::ilogb(x)) + 1;
}

double error_ulps_plain(float kf, double observed) {
  if (!std::isfinite(kf) || !(observed >= 0)) return -1;
  const float up = std::nextafter(std::fabs(kf), INFINITY);
  const double ulp = static_cast<double>(up) - static_cast<double>(std::fabs(kf));
  return ulp > 0 ? observed / ulp : -1;
}

TEST(FuzzFeatures, BitBucketIsTheBitLength) {
  for (const double x : {-1.0, 0.0, 0.5, 0.999, 1.0, 1.5, 2.0, 3.0, 1e9, 4294967295.0, 4294967296.0, 1e300,
                         std::nan(""), static_cast<double>(INFINITY)})
    EXPECT_EQ(qf::bit_bucket(x), bit_bucket_plain(x)) << x;
  for (double x = 1; x < 5e9; x = x * 1.37 + 1) EXPECT_EQ(qf::bit_bucket(x), bit_bucket_plain(x)) << x;
}

TEST(FuzzFeatures, ErrorUlpsFromTheEncoding) {
  for (std::uint64_t b = 0; b <= 0xFFFF'FFFFu; b += 0x00F0'0F01u) {
    const float kf = quadcheck::core::from_bits(static_cast<std::uint32_t>(b));
    const double got = qf::error_ulps(kf, 0.75), want = error_ulps_plain(kf, 0.75);
    EXPECT_TRUE(got == want || (std::isnan(got) && std::isnan(want))) << std::hex << b << ": " << got << " vs " << want;
  }
  for (const float kf : {0.0F, -0.0F, 1.0F, -1.0F, 0x1p-149F, 0x1p-126F, 3.4028235e38F, -3.4028235e38F})
    EXPECT_EQ(qf::error_ulps(kf, 2.0), error_ulps_plain(kf, 2.0)) << kf;
  EXPECT_EQ(qf::error_ulps(INFINITY, 1.0), -1);
  EXPECT_EQ(qf::error_ulps(1.0F, -1.0), -1);
}

}  // namespace
