// The sweeps' fitted growth exponents against the analysis of
// docs/error-analysis.md ("How the error in t grows with conditioning"), and
// the rates of the decision sweeps. Small K: each sweep takes well under a
// second.
#include <gtest/gtest.h>

#include <cmath>

#include "quadcheck/sweep/sweep.hpp"

namespace qs = quadcheck::sweep;

namespace {

qs::Result sweep(qs::Kind k, int points, int per_point) {
  qs::Options o;
  o.kind = k;
  o.points = points;
  o.per_point = per_point;
  return qs::run(o);
}

double fitted(const qs::Result& r, const std::string& field) {
  for (const auto& f : r.fits)
    if (f.field == field) return f.slope;
  ADD_FAILURE() << "no fit of " << field;
  return NAN;
}

void no_bound_bugs(const qs::Result& r) {
  for (const auto& p : r.points) EXPECT_EQ(p.bound_bugs, 0u) << p.parameter;
}

// t error ~ 1/sin(theta).
TEST(Sweep, GrazingTErrorGrowsLikeOneOverSinTheta) {
  const auto r = sweep(qs::Kind::kGrazing, 8, 120);
  no_bound_bugs(r);
  EXPECT_NEAR(fitted(r, "t"), -1.0, 0.15) << qs::table(r);
}

// The normal's (and t's) error ~ D^2 for a unit sphere at distance D.
TEST(Sweep, DistanceNormalErrorGrowsLikeDSquared) {
  const auto r = sweep(qs::Kind::kDistance, 4, 120);  // D = 1, 10, 100, 1000
  no_bound_bugs(r);
  EXPECT_NEAR(fitted(r, "normal"), 2.0, 0.2) << qs::table(r);
  EXPECT_NEAR(fitted(r, "t"), 2.0, 0.2) << qs::table(r);
}

// Half the digits near a double root: t error ~ h^-1/2 while 8h >> u B^2.
TEST(Sweep, DoubleRootTErrorGrowsLikeInverseSqrtOfH) {
  const auto r = sweep(qs::Kind::kDoubleRoot, 9, 120);  // h = 2^-2 .. 2^-10
  no_bound_bugs(r);
  EXPECT_NEAR(fitted(r, "t"), -0.5, 0.15) << qs::table(r);
}

// Floating point is scale-invariant away from overflow and underflow.
TEST(Sweep, ScaleLeavesTheRelativeErrorFlat) {
  const auto r = sweep(qs::Kind::kScale, 5, 120);
  no_bound_bugs(r);
  EXPECT_NEAR(fitted(r, "t"), 0.0, 0.1) << qs::table(r);
}

// Cancellation in the near root as A -> 0: relative error ~ u B^2 / |AC| ~ 1/alpha.
TEST(Sweep, NearPlanarTErrorGrowsLikeOneOverA) {
  const auto r = sweep(qs::Kind::kNearPlanar, 6, 120);  // alpha = 2^-4 .. 2^-14
  no_bound_bugs(r);
  EXPECT_NEAR(fitted(r, "t"), -1.0, 0.15) << qs::table(r);
}

// Decisions: far from the threshold nothing is at risk or flips; close to
// it decisions are at risk, and flips (never more than the decisions at
// risk) appear near eps. At the cap the hit's float quantisation (ulp 2^-4 at
// 10^6) leaves decisions at risk without a flip in these samples.
void decision_sweep(qs::Kind k, bool flips) {
  const auto r = sweep(k, 8, 150);
  no_bound_bugs(r);
  EXPECT_EQ(r.points.front().flip_rate, 0.0) << qs::table(r);
  EXPECT_EQ(r.points.front().at_risk_rate, 0.0) << qs::table(r);
  EXPECT_GT(r.points.back().at_risk_rate, 0.3) << qs::table(r);
  if (flips) {
    EXPECT_GT(r.points.back().flip_rate, 0.1) << qs::table(r);
  }
  for (const auto& p : r.points) EXPECT_LE(p.flip_rate, p.at_risk_rate) << p.parameter;
}
TEST(Sweep, NearEpsFlipsOnlyNearTheThreshold) { decision_sweep(qs::Kind::kNearEps, true); }
TEST(Sweep, NearCapFlipsOnlyNearTheThreshold) { decision_sweep(qs::Kind::kNearCap, false); }

TEST(Sweep, KindNamesRoundTrip) {
  for (qs::Kind k : qs::kKinds) EXPECT_EQ(qs::parse_kind(qs::kind_name(k)), k);
  EXPECT_FALSE(qs::parse_kind("grazin").has_value());
}

}  // namespace
