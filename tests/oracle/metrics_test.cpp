// Word metrics: ULP distance by encoding, +-0, NaN, infinities, Herbie bits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support.hpp"

namespace quadcheck::oracle {
namespace {

using testing::f;

TEST(Metrics, UlpsByEncoding) {
  EXPECT_EQ(word_metric(1.0F, 1.0F).ulps, 0u);
  EXPECT_EQ(word_metric(1.0F, std::nextafter(1.0F, 2.0F)).ulps, 1u);
  EXPECT_EQ(word_metric(f(0x00000001u), f(0x80000001u)).ulps, 2u);  // across zero
  EXPECT_EQ(word_metric(std::numeric_limits<float>::max(), INFINITY).ulps, 1u);
  EXPECT_EQ(word_metric(-INFINITY, INFINITY).ulps, 2u * 0x7F800000u);
  EXPECT_DOUBLE_EQ(word_metric(1.0F, std::nextafter(1.0F, 2.0F)).bits, 1.0);
  EXPECT_DOUBLE_EQ(word_metric(2.0F, f(0x40000003u)).bits, 2.0);
}

TEST(Metrics, SignedZero) {
  const WordMetric m = word_metric(0.0F, -0.0F);
  EXPECT_EQ(m.ulps, 0u);
  EXPECT_TRUE(m.zero_signs_differ);
  EXPECT_FALSE(word_metric(0.0F, 0.0F).zero_signs_differ);
}

TEST(Metrics, NaN) {
  const float qnan = f(0x7FC00000u), other = f(0xFFC00000u);
  EXPECT_EQ(word_metric(qnan, other).ulps, 0u);  // both NaN: no distance
  EXPECT_TRUE(word_metric(qnan, other).nan_kernel);
  const WordMetric m = word_metric(qnan, 1.0F);
  EXPECT_EQ(m.ulps, kNanUlps);
  EXPECT_EQ(m.bits, 32.0);
  EXPECT_TRUE(m.nan_kernel);
  EXPECT_FALSE(m.nan_reference);
}

TEST(Metrics, NormalAngleAndLength) {
  Reference r;
  r.words = {2, -1, 0, 0, -1, 0, 0, 0};
  r.normal = {-1, 0, 0};
  r.normal_defined = true;
  core::Words8 k = r.words;
  k[4] = -0.5F;
  k[5] = 0.5F;  // 45 degrees off, length sqrt(1/2)
  const Metrics m = metrics(k, r);
  EXPECT_TRUE(m.hit_agrees);
  EXPECT_TRUE(m.index_agrees);
  EXPECT_NEAR(m.normal_angle, M_PI / 4, 1e-15);
  EXPECT_NEAR(m.normal_length_error, std::sqrt(0.5) - 1, 1e-15);
  core::Words8 miss = r.words;
  miss[0] = -1;
  const Metrics mm = metrics(miss, r);
  EXPECT_FALSE(mm.hit_agrees);
  EXPECT_TRUE(std::isnan(mm.normal_angle));
}

}  // namespace
}  // namespace quadcheck::oracle
