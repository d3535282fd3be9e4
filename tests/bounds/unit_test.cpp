// Hand-checkable cases for oracle::bound() (docs/error-analysis.md), both
// methods (enclosure, the default; running):
//  * an exactly computed quadric: every running bound is 0, every enclosure
//    bound is below 2^-36 of its value, and nothing is at risk;
//  * a single rounding: the bound is that operation's exact rounding error
//    (running: times 1 + 2^-40; enclosure: plus 2^-48 of the value);
//  * a trace from elsewhere: the running replay refuses it, the enclosure
//    bounds its floats;
//  * the textbook root formula's cancellation: -B - sqrt(disc) for B < 0,
//    C small; the small root's relative error grows like B^2/(4AC) (measured
//    on a constructed family, slope fitted), the large root's does not;
//  * FTZ: a flushed input word's value enters the bound;
//  * the minimal flip vectors of docs/oracle.md: the flipped decision is at risk.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <vector>

#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/random.hpp"
#include "quadcheck/vectors/stress.hpp"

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
Eval run_bound(const vectors::Vector& v, const core::Profile& p = {}, BoundMethod m = BoundMethod::kEnclosure) {
  Eval r;
  r.out = core::evaluate(v.input(), p, &r.tr);
  r.b = bound(v, r.tr, p, m);
  r.c = check(v, r.tr, p, r.b);
  return r;
}

constexpr vectors::Coeffs kSphere{1, 0, 0, 0, 1, 0, 0, 1, 0, -1};

TEST(BoundsUnit, ExactlyComputedSphereHasZeroRunningBounds) {
  // t = 2: A = 1, B = -6, C = 8, disc = 4, ds = 2, t0 = 2, t1 = 4, all exact in float.
  const auto v = make({kSphere}, {{-3, 0, 0}, {1, 0, 0}});
  const Eval r = run_bound(v, {}, BoundMethod::kRunning);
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

TEST(BoundsUnit, ExactlyComputedSphereHasNegligibleEnclosureBounds) {
  // The same exact quadric: the enclosures of the semi-static filter are a
  // few 2^-50 of the terms' magnitudes wide, so every bound is far below one
  // float ulp of its value (and above the observed 0), nothing is at risk.
  const auto v = make({kSphere}, {{-3, 0, 0}, {1, 0, 0}});
  const Eval r = run_bound(v, {}, BoundMethod::kEnclosure);
  ASSERT_TRUE(r.b.defined);
  ASSERT_TRUE(r.c.same_hit);
  EXPECT_TRUE(r.c.all_within());
  for (const FieldCheck& fc : r.c.quads[0]) {
    EXPECT_EQ(fc.observed, 0.0);
    EXPECT_LE(fc.bound, 0x1p-36 * std::max(1.0, std::fabs(fc.exact)));
  }
  EXPECT_LE(r.b.t, 0x1p-36 * 2);
  for (double p : r.b.point) EXPECT_LE(p, 0x1p-36 * 3);
  EXPECT_FALSE(r.b.any_at_risk()) << r.b.describe();
  EXPECT_TRUE(r.b.invsqrt_estimate_certain);
}

TEST(BoundsUnit, OneRoundingIsBoundedByItsExactError) {
  // A = (1 * dx) * dx with dx = float(1/3): one rounding, no propagation.
  const float dx = 1.0F / 3.0F;
  const auto v = make({kSphere}, {{-3, 0, 0}, {dx, 0, 0}});
  const double exact = static_cast<double>(dx) * static_cast<double>(dx);
  const double err = std::fabs(static_cast<double>(dx * dx) - exact);
  ASSERT_GT(err, 0.0);
  // Running: the exact local error times the one safety factor (1 + 2^-40)
  // of the round-to-nearest bound arithmetic (bounds.cpp, fix()).
  const Eval run = run_bound(v, {}, BoundMethod::kRunning);
  EXPECT_GE(run.b.quads[0].A, err);
  EXPECT_LE(run.b.quads[0].A, err * (1 + 0x1p-39));
  EXPECT_EQ(run.c.quads[0][0].observed, err);
  EXPECT_TRUE(run.c.all_within());
  // Enclosure: the error plus the enclosure's half width, 2^-50 |A| here.
  const Eval enc = run_bound(v, {}, BoundMethod::kEnclosure);
  EXPECT_GE(enc.b.quads[0].A, err);
  EXPECT_LE(enc.b.quads[0].A, err + 0x1p-48 * exact);
  EXPECT_TRUE(enc.c.all_within());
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
  std::vector<double> ks, lt0, lb0, lr0;
  std::printf("%4s %14s %14s %14s %14s %14s\n", "k", "med rel t0", "enclosure t0", "running t0", "med rel t1", "u/c");
  for (int k = 4; k <= 20; k += 2) {
    std::vector<double> e0, e1, b0, r0;
    for (int s = 0; s < 400; ++s) {
      const float c = static_cast<float>(std::ldexp(rng.uniform(1, 2), -k));
      const Eval r = run_bound(cancellation(c));
      const Eval rr = run_bound(cancellation(c), {}, BoundMethod::kRunning);
      ASSERT_TRUE(r.c.all_within());
      ASSERT_TRUE(rr.c.all_within());
      const FieldCheck& t0 = r.c.quads[0][5];
      const FieldCheck& t1 = r.c.quads[0][6];
      e0.push_back(t0.observed / t0.exact);
      b0.push_back(t0.bound / t0.exact);
      r0.push_back(rr.c.quads[0][5].bound / t0.exact);
      e1.push_back(t1.observed / t1.exact);
    }
    auto med = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double m0 = med(e0), m1 = med(e1), mb = med(b0), mr = med(r0);
    std::printf("%4d %14.3g %14.3g %14.3g %14.3g %14.3g\n", k, m0, mb, mr, m1, std::ldexp(0x1p-24, k));
    ks.push_back(k);
    lt0.push_back(std::log2(m0));
    lb0.push_back(std::log2(mb));
    lr0.push_back(std::log2(mr));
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
  const double s_obs = slope(lt0), s_bnd = slope(lb0), s_run = slope(lr0);
  std::printf("slope of log2(median relative error of t0) vs k: observed %.3f, enclosure bound %.3f, running bound %.3f\n",
              s_obs, s_bnd, s_run);
  EXPECT_NEAR(s_obs, 1.0, 0.15);
  EXPECT_NEAR(s_bnd, 1.0, 0.15);
  EXPECT_NEAR(s_run, 1.0, 0.15);
}

// ---- Conditioning claims of docs/error-analysis.md, measured ----------------

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
// Least-squares slope of y against x.
double fit_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(x.size()), my /= static_cast<double>(x.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}
constexpr double kU = 0x1p-24;  // unit roundoff of float

// Near a double root. Unit sphere at the origin, ray along +x from
// (ox, 1 - h, 0), ox in [-128, -64]: A = 1, B = 2 ox exact, C rounds; the
// exact disc is 4(1 - y^2) ~ 8h, the kernel's has an absolute error ~ u B^2.
// For 8h >> u B^2 the roots' relative error is ~ u|ox|/sqrt(8h) (slope -1/2
// in h); at the exact tangent (y = 1, exact disc 0) both roots are off by
// ~ sqrt(u)|t|, or the kernel's disc comes out negative (a miss).
TEST(BoundsUnit, DoubleRootLosesHalfTheDigits) {
  vectors::Rng rng(12);
  std::vector<double> lh, lt;
  std::printf("%5s %10s %12s %12s %12s %12s %12s %8s %8s\n", "k", "med h", "med rel t0", "med rel t1", "u L/sqrt8h",
              "max rel t0", "med t0 d>0", "disc=0", "disc<0");
  for (int k = 2; k <= 26; k += 2) {
    const bool tangent = k == 26;  // the last row: y = 1 exactly
    std::vector<double> hs, e0, e1, pr, epos;
    int miss = 0, zero = 0, n = 0;
    for (int s = 0; s < 200; ++s) {
      // Centre: multiples of 1/4 in [-4, 4], so the coefficients (j = |c|^2 - 1
      // included) are exact and the tangent ray y = cy + 1 has exact disc 0
      // (vectors/stress.hpp, the sweep's construction).
      const vectors::Vector v = vectors::stress::double_root(tangent ? 0.0 : std::ldexp(1.0, -k), rng);
      const std::array<float, 3> c{-v.quads[0][3], -v.quads[0][6], -v.quads[0][8]};
      const float ox = v.ray.origin[0], y = v.ray.origin[1];
      const double h = 1 - (static_cast<double>(y) - static_cast<double>(c[1]));  // exact: floats
      const Eval r = run_bound(v);
      ASSERT_TRUE(r.c.all_within());
      ++n;
      if (r.tr.quads[0].branch == core::Branch::kDiscNegative) {
        ++miss;
        continue;
      }
      const FieldCheck& t0 = r.c.quads[0][5];
      const FieldCheck& t1 = r.c.quads[0][6];
      ASSERT_TRUE(t0.defined && t1.defined);
      hs.push_back(h);
      if (r.tr.quads[0].disc == 0.0F) ++zero;
      else epos.push_back(t0.observed / t0.exact);
      e0.push_back(t0.observed / t0.exact);
      e1.push_back(t1.observed / t1.exact);
      // The prediction u L / sqrt(8h); none at the tangent itself (h = 0).
      if (h > 0) pr.push_back(kU * (static_cast<double>(c[0]) - static_cast<double>(ox)) / std::sqrt(8 * h));
    }
    const double m0 = median(e0), m1 = median(e1), mh = median(hs);
    const double mx = *std::max_element(e0.begin(), e0.end()), mp = median(epos);
    if (tangent)
      std::printf("%5s %10.3g %12.3g %12.3g %12s %12.3g %12.3g %4d/%d %4d/%d\n", "tang", 0.0, m0, m1, "-", mx, mp, zero,
                  n, miss, n);
    else
      std::printf("%5d %10.3g %12.3g %12.3g %12.3g %12.3g %12.3g %4d/%d %4d/%d\n", k, mh, m0, m1, median(pr), mx, mp,
                  zero, n, miss, n);
    EXPECT_LT(mx, 2 * std::sqrt(kU));  // never worse than about half the digits
    if (tangent) {
      // The kernel's disc is a few ulps of B^2 (~u B^2) of either sign, or 0:
      // when it is positive, both roots lose about half their digits.
      EXPECT_GT(mp, std::sqrt(kU) / 8);
      EXPECT_LT(mp, std::sqrt(kU) * 2);
      EXPECT_GT(miss, 0);
      EXPECT_GT(zero, 0);
    } else if (k >= 4 && k <= 10) {  // 8h >> u B^2 ~ 2^-11
      lh.push_back(std::log2(mh));
      lt.push_back(std::log2(m0));
    }
  }
  const double sl = fit_slope(lh, lt);
  std::printf("slope of log2(median relative error of t0) vs log2(h), k = 4..10: %.3f\n", sl);
  EXPECT_NEAR(sl, -0.5, 0.1);
}

// The angle between ray and surface. A ray meets the unit sphere at angle
// theta to the tangent plane (random point and direction, origin L in [2, 4]
// before the hit): disc = 4 A^2 sin^2(theta). The measured sin(theta) is
// sqrt(exact disc / (4 A^2)) of the float inputs (rounding the ray moves it
// for theta below ~ sqrt(uL)). Median relative errors of disc and t0 (the
// entry point) against the median sin(theta) per nominal theta = 2^-j.
TEST(BoundsUnit, GrazingAngleErrorGrowsLikeOneOverSinTheta) {
  vectors::Rng rng(13);
  std::vector<double> ls, ld, lt;
  std::printf("%4s %12s %12s %12s %12s %12s %8s\n", "j", "med sin", "med rel disc", "med rel ds", "med rel t0",
              "med rel t1", "skipped");
  for (int j = 1; j <= 12; ++j) {
    const double th = std::ldexp(1.0, -j);
    std::vector<double> sn, ed, es, e0, e1;
    int skipped = 0;
    for (int s = 0; s < 200; ++s) {
      // A random hit point and tangent (vectors/stress.hpp, the sweep's construction).
      const Eval r = run_bound(vectors::stress::grazing(th, rng));
      ASSERT_TRUE(r.c.all_within());
      const FieldCheck& A = r.c.quads[0][0];
      const FieldCheck& disc = r.c.quads[0][3];
      const FieldCheck& ds = r.c.quads[0][4];
      const FieldCheck& t0 = r.c.quads[0][5];
      const FieldCheck& t1 = r.c.quads[0][6];
      if (!(disc.exact > 0) || !t0.defined || !t1.defined) {  // an exact miss, or the kernel's disc < 0
        ++skipped;
        continue;
      }
      sn.push_back(std::sqrt(disc.exact / (4 * A.exact * A.exact)));
      ed.push_back(disc.observed / disc.exact);
      es.push_back(ds.observed / ds.exact);
      e0.push_back(t0.observed / t0.exact);
      e1.push_back(t1.observed / t1.exact);
    }
    const double ms = median(sn), md = median(ed), m0 = median(e0);
    std::printf("%4d %12.3g %12.3g %12.3g %12.3g %12.3g %4d/200\n", j, ms, md, median(es), m0, median(e1), skipped);
    if (j >= 2 && j <= 8) {  // below: the ray's rounding and the sqrt(u) regime of tangency
      ls.push_back(std::log2(ms));
      ld.push_back(std::log2(md));
      lt.push_back(std::log2(m0));
    }
  }
  const double sd = fit_slope(ls, ld), st = fit_slope(ls, lt);
  std::printf("slopes vs log2(sin theta), theta = 2^-2..2^-8: disc %.3f, t0 %.3f\n", sd, st);
  EXPECT_NEAR(sd, -2.0, 0.2);
  EXPECT_NEAR(st, -1.0, 0.15);
}

// Gradient cancellation. Unit sphere centred at distance D from the
// coordinate origin, ray origin 3 from the centre aimed within 0.7 of it.
// Error of the kernel's normal against (a) (Euclidean norm of the component
// errors), of its t, and of the gradient step alone: the direction of the
// kernel's normal against that of M p + m computed in double from the
// kernel's own point p (so the fast inverse square root's approximation,
// common to both, and the point's error are left out).
TEST(BoundsUnit, NormalErrorGrowsWithDistanceFromOrigin) {
  vectors::Rng rng(14);
  std::vector<double> lD, ln, lg, ltt;
  std::printf("%6s %14s %14s %14s %14s\n", "D", "med |dn|", "med |dt|", "med given t", "ratio |dn| to D=1");
  double n1 = 0;
  for (double D = 1; D <= 1000; D *= 10) {
    std::vector<double> en, et, eg;
    for (int s = 0; s < 200; ++s) {
      // vectors/stress.hpp, the sweep's construction; the centre as floats.
      const vectors::Vector v = vectors::stress::distance(D, rng);
      const core::Ray& ray = v.ray;
      const std::array<float, 3> c{-v.quads[0][3], -v.quads[0][6], -v.quads[0][8]};
      const Eval r = run_bound(v);
      ASSERT_TRUE(r.c.all_within());
      ASSERT_TRUE(r.c.same_hit);
      double dn2 = 0;
      for (const FieldCheck& fc : r.c.normal) dn2 += fc.observed * fc.observed;
      en.push_back(std::sqrt(dn2));
      et.push_back(r.c.t.observed);
      // Gradient step alone.
      std::array<double, 3> g{}, k{};
      double gg = 0, kk = 0;
      for (std::size_t i = 0; i < 3; ++i) {
        g[i] = static_cast<double>(ray.origin[i]) +
               static_cast<double>(r.tr.t_final) * static_cast<double>(ray.direction[i]) - static_cast<double>(c[i]);
        k[i] = static_cast<double>(r.out.words[core::layout::kOutNormal + i]);
        gg += g[i] * g[i], kk += k[i] * k[i];
      }
      double dg2 = 0;
      for (std::size_t i = 0; i < 3; ++i) {
        const double dd = k[i] / std::sqrt(kk) - g[i] / std::sqrt(gg);
        dg2 += dd * dd;
      }
      eg.push_back(std::sqrt(dg2));
    }
    const double mn = median(en), mt = median(et), mg = median(eg);
    if (D == 1) n1 = mn;
    std::printf("%6.0f %14.3g %14.3g %14.3g %14.3g\n", D, mn, mt, mg, mn / n1);
    if (D < 10) continue;  // fit D = 10..1000: the D = 1 sphere has no cancellation
    lD.push_back(std::log10(D));
    ln.push_back(std::log10(mn));
    lg.push_back(std::log10(mg));
    ltt.push_back(std::log10(mt));
  }
  const double sn = fit_slope(lD, ln), sg = fit_slope(lD, lg), st = fit_slope(lD, ltt);
  std::printf("slopes vs log10(D), D = 10..1000: normal %.3f, t %.3f, given the kernel's t %.3f\n", sn, st, sg);
  // Not ~D (the estimate of the gradient step alone) but ~D^2: t's error, from
  // the cancellation in C and disc of a quadric far from the origin,
  // dominates; given the kernel's t the rest (point, gradient) grows like D.
  EXPECT_NEAR(sn, 2.0, 0.2);
  EXPECT_NEAR(st, 2.0, 0.2);
  EXPECT_NEAR(sg, 1.0, 0.2);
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

TEST(BoundsUnit, RunningReplayMustReproduceTheTrace) {
  const auto v = make({kSphere}, {{-3, 0.1F, 0}, {1, 0.01F, 0}});
  core::Trace tr;
  core::evaluate(v.input(), {}, &tr);
  tr.quads[0].A = 2.0F;
  EXPECT_THROW(static_cast<void>(bound(v, tr, {}, BoundMethod::kRunning)), std::invalid_argument);
}

TEST(BoundsUnit, EnclosureBoundsTheTracesOwnFloats) {
  // The enclosure method bounds whatever floats the trace holds (a trace from
  // another backend): a wrong A gets a bound that covers its distance to the
  // exact A; a branch its floats do not take is refused.
  const auto v = make({kSphere}, {{-3, 0.1F, 0}, {1, 0.01F, 0}});
  core::Trace tr;
  core::evaluate(v.input(), {}, &tr);
  core::Trace wrong = tr;
  wrong.quads[0].A = 2.0F;
  const VectorBounds b = bound(v, wrong, {}, BoundMethod::kEnclosure);
  EXPECT_GE(b.quads[0].A, 0.99);
  const BoundsCheck c = check(v, wrong, {}, b);
  EXPECT_GT(c.quads[0][0].observed, 0.99);
  EXPECT_TRUE(c.quads[0][0].within);
  core::Trace branch = tr;
  branch.quads[0].branch = core::Branch::kDiscNegative;
  EXPECT_THROW(static_cast<void>(bound(v, branch, {}, BoundMethod::kEnclosure)), std::invalid_argument);
  // A winner that is not one of the evaluated quadrics (review finding: it
  // was read from unset entries).
  for (const std::int32_t index : {1, 49, -2}) {
    core::Trace winner = tr;
    winner.index = index;
    for (const BoundMethod m : {BoundMethod::kEnclosure, BoundMethod::kRunning})
      EXPECT_THROW(static_cast<void>(bound(v, winner, {}, m)), std::invalid_argument) << index;
  }
}

}  // namespace
}  // namespace quadcheck::oracle
