// Correct rounding of the references: ties to even decided exactly,
// overflow to infinity, and the filter agreeing with the exact path.
#include <gtest/gtest.h>

#include <cmath>

#include "support.hpp"

namespace quadcheck::oracle {
namespace {

using testing::make;
using testing::u;

// Plane x = 1 + 2^-23 (d = 1/2, j = -(1 + 2^-23)) from px along +x: the truth
// is linear, t = 1 + 2^-23 - px.
vectors::Vector plane_from(float px) {
  return make({{0, 0, 0, 0.5F, 0, 0, 0, 0, 0, -(1 + 0x1p-23F)}}, {{px, 0, 0}, {1, 0, 0}});
}

TEST(Rounding, TieToEvenDown) {
  // t = 1 + 2^-24: halfway between 1 and 1 + 2^-23; even is 1.
  reset_counters();
  const Reference r = reference(plane_from(0x1p-24F), Which::kGeometric);
  EXPECT_EQ(u(r.words[0]), u(1.0F));
  EXPECT_EQ(counters().midpoints_exact, 1u);
}

TEST(Rounding, TieToEvenUp) {
  // t = 1 + 3 2^-24: halfway between 1 + 2^-23 and 1 + 2^-22; even is 1 + 2^-22.
  const Reference r = reference(plane_from(-0x1p-24F), Which::kGeometric);
  EXPECT_EQ(u(r.words[0]), u(1 + 0x1p-22F));
}

TEST(Rounding, ForcedExactAgrees) {
  Options ex;
  ex.force_exact = true;
  for (float px : {0x1p-24F, -0x1p-24F, 0.25F}) {
    const Reference a = reference(plane_from(px), Which::kGeometric);
    const Reference b = reference(plane_from(px), Which::kGeometric, ex);
    for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(u(a.words[k]), u(b.words[k]));
  }
}

TEST(Rounding, OverflowToInfinity) {
  // Plane x = FLT_MAX along dx = 2^-20: t = FLT_MAX 2^20 rounds to +inf;
  // the point x = FLT_MAX exactly.
  const float big = std::numeric_limits<float>::max();
  const vectors::Vector v = make({{0, 0, 0, 0.5F, 0, 0, 0, 0, 0, -big}}, {{0, 0, 0}, {0x1p-20F, 0, 0}});
  const Reference r = reference(v, Which::kGeometric);
  EXPECT_EQ(u(r.words[0]), u(INFINITY));
  EXPECT_EQ(u(r.words[1]), u(big));
}

TEST(Rounding, EpsilonProfiles) {
  EXPECT_EQ(epsilon(core::Profile{}), 0.0008);
  core::Profile p;
  p.eps = core::EpsCompare::kFloat;
  EXPECT_EQ(epsilon(p), static_cast<double>(static_cast<float>(0.0008)));
  EXPECT_LT(epsilon(p), 0.0008);
}

}  // namespace
}  // namespace quadcheck::oracle
