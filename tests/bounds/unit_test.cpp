// Hand-checkable cases for oracle::bound() (docs/error-analysis.md):
//  * an exactly computed quadric: every bound is 0 and nothing is at risk;
//  * a single rounding: the bound is that operation's exact rounding error (times 1 + 2^-40);
//  * the textbook root formula's cancellation: -B - sqrt(disc) for B < 0,
//    C small; the small root's relative error grows like B^2/(4AC) (measured
//    on a constructed family, slope fitted), the large root's does not;
//  * FTZ: a flushed input word's value enters the bound;
//  * the minimal flip vectors of docs/oracle.md: the flipped decision is at risk.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <vector>

#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/random.hpp"

namespace quadcheck::oracle {
namespace {

float f(std::uint32_t u) { return std::bit_cast<float>(u); }

vectors::Vector make(std::initializer_list<vectors::Coeffs> quads, core::Ray ray) {
  vectors::Vector v;
  v.id = "u";
  v.ray = ray;
  v.quads.assign(quads.begin(), quads.end());
  v.num_quads = static_cast<std::int32_t>(v.quads.size());
  return v;
}

struct Eval {
  core::Trace tr;
  core::Output out;
  VectorBounds b;
  BoundsCheck c;
};
Eval run_bound(const vectors::Vector& v, const core::Profile& p = {}) {
  Eval r;
  r.out = core::evaluate(v.input(), p, &r.tr);
  r.b = bound(v, r.tr, p);
  r.c = check(v, r.tr, p, r.b);
  return r;
}

constexpr vectors::Coeffs kSphere{1, 0, 0, 0, 1, 0, 0, 1, 0, -1};

TEST(BoundsUnit, ExactlyComputedSphereHasZeroBounds) {
  // t = 2: A = 1, B = -6, C = 8, disc = 4, ds = 2, t0 = 2, t1 = 4, all exact in float.
  const Eval r = run_bound(make({kSphere}, {{-3, 0, 0}, {1, 0, 0}}));
  ASSERT_TRUE(r.b.defined);
  const QuadBounds& q = r.b.quads[0];
  EXPECT_EQ(q.A, 0.0);
  EXPECT_EQ(q.B, 0.0);
  EXPECT_EQ(q.C, 0.0);
  EXPECT_EQ(q.disc, 0.0);
  EXPECT_EQ(q.ds, 0.0);
  EXPECT_EQ(q.t0, 0.0);
  EXPECT_EQ(q.t1, 0.0);
  EXPECT_EQ(r.b.t, 0.0);
  for (double p : r.b.point) EXPECT_EQ(p, 0.0);
  EXPECT_FALSE(r.b.any_at_risk()) << r.b.describe();
  ASSERT_TRUE(r.c.same_hit);
  EXPECT_TRUE(r.c.all_within());
  for (const FieldCheck& fc : r.c.quads[0]) EXPECT_EQ(fc.observed, 0.0);
  // The normal: -1 * y with y from the Newton step; the bound covers it.
  EXPECT_GE(r.b.normal[0], r.c.normal[0].observed);
  EXPECT_TRUE(r.b.invsqrt_estimate_certain);  // |n|^2 = 1 exactly
}

TEST(BoundsUnit, OneRoundingIsBoundedByItsExactError) {
  // A = (1 * dx) * dx with dx = float(1/3): one rounding, no propagation.
  const float dx = 1.0F / 3.0F;
  const Eval r = run_bound(make({kSphere}, {{-3, 0, 0}, {dx, 0, 0}}));
  const double exact = static_cast<double>(dx) * static_cast<double>(dx);
  const double err = std::fabs(static_cast<double>(dx * dx) - exact);
  ASSERT_GT(err, 0.0);
  // The exact local error times the one safety factor (1 + 2^-40) of the
  // round-to-nearest bound arithmetic (bounds.cpp, fix()).
  EXPECT_GE(r.b.quads[0].A, err);
  EXPECT_LE(r.b.quads[0].A, err * (1 + 0x1p-39));
  EXPECT_EQ(r.c.quads[0][0].observed, err);
  EXPECT_TRUE(r.c.quads[0][0].within);
  EXPECT_TRUE(r.c.all_within());
}

// x^2 - 2x + c from the origin along x: A = 1, B = -2, C = c exactly.
// Roots 1 -+ sqrt(1 - c): t0 ~ c/2 (small), t1 ~ 2. B^2/(4AC) = 1/c.
vectors::Vector cancellation(float c) { return make({{1, 0, 0, -1, 0, 0, 0, 0, 0, c}}, {{0, 0, 0}, {1, 0, 0}}); }

TEST(BoundsUnit, CancellationInTheSmallRootIsBoundedAndFlaggedNowhere) {
  const float c = 0.004F;  // t0 ~ 0.002 > eps; B^2/(4AC) = 250
  const Eval r = run_bound(cancellation(c));
  ASSERT_EQ(r.tr.quads[0].branch, core::Branch::kNearRoot);
  EXPECT_TRUE(r.c.all_within());
  const FieldCheck& t0 = r.c.quads[0][5];
  const FieldCheck& t1 = r.c.quads[0][6];
  // Small root: relative error far above u = 2^-24, and the bound says so.
  EXPECT_GT(t0.observed / t0.exact, 16 * 0x1p-24);
  EXPECT_GE(t0.bound, t0.observed);
  // Large root: a few u.
  EXPECT_LT(t1.bound / t1.exact, 8 * 0x1p-24);
  EXPECT_FALSE(r.b.any_at_risk()) << r.b.describe();
}

// The claim of docs/error-analysis.md: the relative error of the small root
// grows like B^2/(4AC) = 1/c. Median over random mantissas at each c = m 2^-k;
// the slope of log2(median) against k is 1 (fit), the large root stays flat.
TEST(BoundsUnit, SmallRootErrorGrowsLikeConditionNumber) {
  vectors::Rng rng(11);
  std::vector<double> ks, lt0, lb0;
  std::printf("%4s %14s %14s %14s %14s\n", "k", "med rel t0", "med relbnd t0", "med rel t1", "u/c");
  for (int k = 4; k <= 20; k += 2) {
    std::vector<double> e0, e1, b0;
    for (int s = 0; s < 400; ++s) {
      const float c = static_cast<float>(std::ldexp(rng.uniform(1, 2), -k));
      const Eval r = run_bound(cancellation(c));
      ASSERT_TRUE(r.c.all_within());
      const FieldCheck& t0 = r.c.quads[0][5];
      const FieldCheck& t1 = r.c.quads[0][6];
      e0.push_back(t0.observed / t0.exact);
      b0.push_back(t0.bound / t0.exact);
      e1.push_back(t1.observed / t1.exact);
    }
    auto med = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double m0 = med(e0), m1 = med(e1), mb = med(b0);
    std::printf("%4d %14.3g %14.3g %14.3g %14.3g\n", k, m0, mb, m1, std::ldexp(0x1p-24, k));
    ks.push_back(k);
    lt0.push_back(std::log2(m0));
    lb0.push_back(std::log2(mb));
    EXPECT_LT(m1, 0x1p-23);  // the large root: no cancellation
  }
  auto slope = [&](const std::vector<double>& y) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < ks.size(); ++i) mx += ks[i], my += y[i];
    mx /= static_cast<double>(ks.size()), my /= static_cast<double>(ks.size());
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < ks.size(); ++i) sxy += (ks[i] - mx) * (y[i] - my), sxx += (ks[i] - mx) * (ks[i] - mx);
    return sxy / sxx;
  };
  const double s_obs = slope(lt0), s_bnd = slope(lb0);
  std::printf("slope of log2(median relative error of t0) vs k: observed %.3f, bound %.3f\n", s_obs, s_bnd);
  EXPECT_NEAR(s_obs, 1.0, 0.15);
  EXPECT_NEAR(s_bnd, 1.0, 0.15);
}

TEST(BoundsUnit, FlushedInputWordEntersTheBound) {
  // A subnormal cross term b: exact A = 1 + 2b dx dy; under FTZ b reads as 0.
  vectors::Coeffs q = kSphere;
  q[1] = f(0x00400000u);  // 2^-127
  const auto v = make({q}, {{-3, 0.5F, 0}, {1, 1, 0}});
  const core::Profile ftz = *core::find_preset("hw-ftz");
  const Eval r = run_bound(v, ftz);
  EXPECT_GT(r.b.quads[0].A, 0.0);
  EXPECT_GT(r.c.quads[0][0].observed, 0.0);  // exact A differs from the kernel's
  EXPECT_TRUE(r.c.all_within());
  const Eval ieee = run_bound(v);
  EXPECT_TRUE(ieee.c.all_within());
}

struct FlipCase {
  const char* name;
  vectors::Vector v;
  Class cls;
  Decision d;
};

TEST(BoundsUnit, MinimalFlipVectorsAreAtRisk) {
  const std::vector<FlipCase> cases = {
      {"flip_a_zero", make({{1, 0x1p-30F, 0, -1, -1, 0, 0, 0, 0, 1}}, {{0, 0, 0}, {1, 1, 0}}), Class::kFlipAZero,
       Decision::kAZero},
      {"flip_disc_sign", make({kSphere}, {{-3, 1 + 0x1p-23F, 0}, {1, 0, 0}}), Class::kFlipDiscSign,
       Decision::kDiscSign},
      {"flip_eps_t1", make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -(1 + 0x1p-23F)}}, {{f(0x3F7FCB93u), 0, 0}, {1, 0, 0}}),
       Class::kFlipEpsT1, Decision::kEpsT1},
      {"flip_eps_t0", make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -(1 + 0x1p-23F)}}, {{f(0xBF801A37u), 0, 0}, {1, 0, 0}}),
       Class::kFlipEpsT0, Decision::kEpsT0},
      {"flip_nearest",
       make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -(1 - 0x1p-24F)}, {1, 0, 0, 0, 0, 0, 0, 0, 0, -1}}, {{-3, 0, 0}, {1, 0, 0}}),
       Class::kFlipNearest, Decision::kNearest},
      {"flip_cap", make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -1000000192512.0F}}, {{0, 0, 0}, {1, 0, 0}}), Class::kFlipCap,
       Decision::kCapBound},
  };
  for (const FlipCase& fc : cases) {
    SCOPED_TRACE(fc.name);
    const Eval r = run_bound(fc.v);
    vectors::Result res;
    res.words = r.out.words;
    const Judgement j = judge(fc.v, res);
    ASSERT_EQ(j.rounding, fc.cls) << j.explanation;
    EXPECT_TRUE(r.b.at_risk_of(fc.d)) << r.b.describe();
    EXPECT_TRUE(r.c.all_within());
  }
  // And the agreeing, inexact case: no decision at risk.
  const Eval ok = run_bound(make({kSphere}, {{-3, 0.1F, 0.2F}, {1, 0.01F, 0.003F}}));
  EXPECT_FALSE(ok.b.any_at_risk()) << ok.b.describe();
  EXPECT_GT(ok.b.t, 0.0);
  EXPECT_TRUE(ok.c.all_within());
}

TEST(BoundsUnit, OutsideTheDomainIsUndefined) {
  auto v = make({kSphere}, {{-3, 0, 0}, {1, 0, 0}});
  v.quads[0][0] = INFINITY;
  EXPECT_FALSE(bound(v).defined);
}

TEST(BoundsUnit, MismatchedTraceThrows) {
  const auto v = make({kSphere}, {{-3, 0.1F, 0}, {1, 0.01F, 0}});
  core::Trace tr;
  core::evaluate(v.input(), {}, &tr);
  tr.quads[0].A = 2.0F;
  EXPECT_THROW(static_cast<void>(bound(v, tr, {})), std::invalid_argument);
}

}  // namespace
}  // namespace quadcheck::oracle
