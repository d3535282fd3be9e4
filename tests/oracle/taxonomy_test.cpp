// One minimal vector per class of the taxonomy (docs/oracle.md), each with
// expectations derived by hand (and cross-checked with an independent
// float32/rational emulation, recorded in the comments).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "support.hpp"

namespace quadcheck::oracle {
namespace {

using testing::f;
using testing::kNegSphere;
using testing::kSphere;
using testing::make;
using testing::model_result;
using testing::u;

const core::Ray kAlongX{{-3, 0, 0}, {1, 0, 0}};

Judgement run(const vectors::Vector& v, const Options& o = {}) {
  Judgement j = judge(v, model_result(v, o.profile), o);
  // The filter and the exact path agree on every vector here.
  Options ex = o;
  ex.force_exact = true;
  const Judgement je = judge(v, model_result(v, o.profile), ex);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(u(j.exact_kernel.words[k]), u(je.exact_kernel.words[k])) << k;
    EXPECT_EQ(u(j.geometric.words[k]), u(je.geometric.words[k])) << k;
  }
  EXPECT_EQ(j.cls, je.cls);
  EXPECT_NE(j.cls, Class::kUnexplained) << j.explanation;
  // Given the model's run (the fuzz targets' form), judge() judges the same.
  core::Trace tr;
  const core::Output out = core::evaluate(v.input(), o.profile, &tr);
  const Judgement jg = judge(v, model_result(v, o.profile), o, out, tr);
  EXPECT_EQ(jg.cls, j.cls);
  EXPECT_EQ(jg.rounding, j.rounding);
  EXPECT_EQ(jg.geometry, j.geometry);
  EXPECT_EQ(jg.backend_matches_model, j.backend_matches_model);
  EXPECT_EQ(jg.kernel_index, j.kernel_index);
  EXPECT_EQ(jg.flip_quad, j.flip_quad);
  EXPECT_EQ(jg.explanation, j.explanation);
  EXPECT_EQ(jg.bound_applies, j.bound_applies);
  EXPECT_EQ(jg.bounds.describe(), j.bounds.describe());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(jg.worst_ratio), std::bit_cast<std::uint64_t>(j.worst_ratio));
  return j;
}

// Sphere from (-3,0,0) along +x: A = 1, B = -6, C = 8, disc = 4, t0 = 2,
// t1 = 4, all exact in float. Hit (-1,0,0); n = (-1, +0, +0), |n|^2 = 1;
// calcInvSqRoot(1): y0 = 0x3F7759DF, and y0 (3/2 - y0^2/2) rounds to the same
// float as the kernel's three float operations (-0.99830717). All 8 words equal.
TEST(Taxonomy, AgreesExactly) {
  const Judgement j = run(make({kSphere}, kAlongX));
  EXPECT_EQ(j.cls, Class::kAgreesExactly) << j.explanation;
  EXPECT_EQ(j.rounding, Class::kAgreesExactly);
  EXPECT_EQ(j.geometry, Class::kAgreesExactly);
  EXPECT_EQ(j.exact_kernel.words[0], 2.0F);
  EXPECT_EQ(u(j.exact_kernel.words[1]), u(-1.0F));
  EXPECT_EQ(u(j.exact_kernel.words[2]), u(0.0F));
  EXPECT_EQ(u(j.exact_kernel.words[4]), 0xBF7F910Fu);  // -0.99830717
  EXPECT_EQ(u(j.exact_kernel.words[5]), u(0.0F));
  EXPECT_EQ(j.exact_kernel.words[7], 0.0F);
  // (b): exact unit normal (-1, 0, 0); the kernel's is 0.17% short.
  EXPECT_EQ(j.geometric.words[4], -1.0F);
  EXPECT_NEAR(j.vs_geometric.normal_length_error, -1.6928e-3, 1e-6);
  EXPECT_EQ(j.vs_geometric.normal_angle, 0.0);
  EXPECT_EQ(j.vs_exact.max_bits, 0.0);
}

// Miss: empty scene. The kernel writes -1 and keeps words 1-7.
TEST(Taxonomy, MissAgrees) {
  vectors::Vector v = make({}, kAlongX);
  v.out_init = {5, 6, 7, 8, 9, 10, 11, 12};
  const Judgement j = run(v);
  EXPECT_EQ(j.cls, Class::kAgreesExactly);
  EXPECT_EQ(j.exact_kernel.words[0], -1.0F);
  EXPECT_EQ(j.exact_kernel.words[3], 8.0F);
}

// Off-axis sphere hit: irrational t. Same decisions; words differ by rounding.
TEST(Taxonomy, RoundingOnly) {
  const Judgement j = run(make({kSphere}, {{-3, 0.1F, 0.2F}, {1, 0.01F, 0.003F}}));
  EXPECT_EQ(j.cls, Class::kRoundingOnly) << j.explanation;
  EXPECT_EQ(j.kernel_index, 0);
  EXPECT_TRUE(j.vs_exact.index_agrees);
  EXPECT_LE(j.vs_exact.words[0].ulps, 4u);
  EXPECT_LE(j.vs_exact.max_bits, 4.0);
  EXPECT_LT(j.vs_exact.normal_angle, 1e-6);
}

// x^2 + 2 2^-30 xy - y^2 - 2x + 1 along (1,1,0) from 0: exact A = 1 + 2^-29 - 1
// = 2^-29, but float (1 + 2^-29) rounds to 1, so float A = 0: skipped. Exact:
// B = -2, C = 1, roots ~0.5 and ~2^30: near root 0.5 taken.
TEST(Taxonomy, FlipAZero) {
  const Judgement j = run(make({{1, 0x1p-30F, 0, -1, -1, 0, 0, 0, 0, 1}}, {{0, 0, 0}, {1, 1, 0}}));
  EXPECT_EQ(j.cls, Class::kFlipAZero) << j.explanation;
  EXPECT_EQ(j.flip_quad, 0);
  EXPECT_EQ(j.quads[0].kernel_branch, core::Branch::kAZero);
  EXPECT_EQ(j.quads[0].exact_branch, core::Branch::kNearRoot);
  EXPECT_EQ(j.quads[0].sign_a, Sign::kPos);
  EXPECT_EQ(j.kernel_index, -1);
  EXPECT_EQ(j.exact_kernel.index, 0);
}

// Sphere, origin (-3, 1 + 2^-23, 0): exact disc = 4 (1 - y^2) < 0 (a miss);
// float C = (9 + y^2) - 1 rounds 10 + 2^-22 to 10, so C = 9, disc = 0: a
// tangent hit at t = 3.
TEST(Taxonomy, FlipDiscSign) {
  const Judgement j = run(make({kSphere}, {{-3, 1 + 0x1p-23F, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kFlipDiscSign) << j.explanation;
  EXPECT_EQ(j.quads[0].sign_disc, Sign::kNeg);
  EXPECT_EQ(j.quads[0].kernel_branch, core::Branch::kNearRoot);
  EXPECT_EQ(j.exact_kernel.index, -1);
  EXPECT_EQ(j.kernel_index, 0);
}

// x^2 - (1 + 2^-23) along +x from px = 0x3F7FCB93: exact t1 = sqrt(1 + 2^-23)
// - px is just above eps; float t1 = 0.00079995394 < eps: skipped.
TEST(Taxonomy, FlipEpsT1) {
  const Judgement j = run(make({{1, 0, 0, 0, 0, 0, 0, 0, 0, f(0xBF800001u)}}, {{f(0x3F7FCB93u), 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kFlipEpsT1) << j.explanation;
  EXPECT_EQ(j.quads[0].kernel_branch, core::Branch::kBehind);
  EXPECT_EQ(j.quads[0].exact_branch, core::Branch::kFarRoot);
  EXPECT_EQ(j.quads[0].larger_vs_eps, Sign::kPos);
}

// Same quadric from px = 0xBF801A37: exact t0 = -px - sqrt(1 + 2^-23) is just
// below eps (far root ~2.0008 taken); float t0 = 0.00080001354 > eps (near root).
TEST(Taxonomy, FlipEpsT0) {
  const Judgement j = run(make({{1, 0, 0, 0, 0, 0, 0, 0, 0, f(0xBF800001u)}}, {{f(0xBF801A37u), 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kFlipEpsT0) << j.explanation;
  EXPECT_EQ(j.quads[0].kernel_branch, core::Branch::kNearRoot);
  EXPECT_EQ(j.quads[0].exact_branch, core::Branch::kFarRoot);
  EXPECT_EQ(j.kernel_index, 0);
  EXPECT_EQ(j.exact_kernel.index, 0);
  EXPECT_NEAR(j.exact_kernel.t, 2.0008, 1e-4);
}

// Quadric 0: x^2 - (1 - 2^-24), exact t = 3 - sqrt(1 - 2^-24) = 2 + 3e-8;
// float C = 9 - (1 - 2^-24) rounds to 8, t = 2. Quadric 1: x^2 - 1, t = 2
// exactly. Float: a tie, the first (0) wins; exact: 1 is nearer.
TEST(Taxonomy, FlipNearest) {
  const Judgement j = run(make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -(1 - 0x1p-24F)}, {1, 0, 0, 0, 0, 0, 0, 0, 0, -1}}, kAlongX));
  EXPECT_EQ(j.cls, Class::kFlipNearest) << j.explanation;
  EXPECT_EQ(j.kernel_index, 0);
  EXPECT_EQ(j.exact_kernel.index, 1);
  EXPECT_EQ(j.quads[0].flip, Class::kAgreesExactly);
  EXPECT_EQ(j.quads[1].flip, Class::kAgreesExactly);
}

// x^2 - F, F = 15258792 * 2^16 = 1000000192512: exact t = sqrt(F) =
// 1000000.0963 < 1000000.125; float ds = sqrt(4F) rounds to 2000000.25, t =
// 1000000.125, not below the initial t_final: a miss.
TEST(Taxonomy, FlipCap) {
  const Judgement j = run(make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -1000000192512.0F}}, {{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kFlipCap) << j.explanation;
  EXPECT_EQ(j.kernel_index, -1);
  EXPECT_EQ(j.exact_kernel.index, 0);
  EXPECT_EQ(j.exact_kernel.words[0], 1000000.125F);  // t rounds to the cap's float
  EXPECT_EQ(j.quads[0].exact_branch, core::Branch::kFarRoot);
  EXPECT_EQ(j.quads[0].kernel_branch, core::Branch::kFarRoot);
}

// Plane x = 2 as a quadric (d = 1/2, j = -2): A = 0, B = 1, C = -2: the kernel
// skips it; the truth hits at t = 2, point (2,0,0), unit normal (1,0,0).
TEST(Taxonomy, GeomLinearSkipped) {
  const Judgement j = run(make({{0, 0, 0, 0.5F, 0, 0, 0, 0, 0, -2}}, {{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kGeomLinearSkipped) << j.explanation;
  EXPECT_EQ(j.rounding, Class::kAgreesExactly);
  EXPECT_EQ(j.exact_kernel.index, -1);
  EXPECT_EQ(j.geometric.index, 0);
  EXPECT_EQ(j.geometric.candidate, Candidate::kLinear);
  EXPECT_EQ(j.geometric.words[0], 2.0F);
  EXPECT_EQ(j.geometric.words[1], 2.0F);
  EXPECT_EQ(j.geometric.words[4], 1.0F);
  EXPECT_EQ(u(j.geometric.words[5]), 0u);
}

// Negated sphere from (-3,0,0): A = -1, B = 6, C = -8, disc = 4; t0 =
// (-6 - 2)/(-2) = 4 > eps is taken: the far side. Truth: t = 2.
TEST(Taxonomy, GeomNegativeAFarRoot) {
  const Judgement j = run(make({kNegSphere}, kAlongX));
  EXPECT_EQ(j.cls, Class::kGeomNegativeAFarRoot) << j.explanation;
  EXPECT_EQ(j.exact_kernel.words[0], 4.0F);
  EXPECT_EQ(j.geometric.words[0], 2.0F);
  EXPECT_EQ(j.geometric.words[1], -1.0F);
  EXPECT_EQ(j.geometric.words[4], 1.0F);  // gradient of -(x^2+...) at (-1,0,0)
  EXPECT_EQ(j.rounding, Class::kAgreesExactly);
}

// Negated sphere from the centre: A = -1, B = 0, C = 1: t1 = 2/(-2) = -1 < eps:
// skipped, though t0 = 1 is a hit (the truth's).
TEST(Taxonomy, GeomNegativeAInsideSkipped) {
  const Judgement j = run(make({kNegSphere}, {{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kGeomNegativeAInsideSkipped) << j.explanation;
  EXPECT_EQ(j.exact_kernel.index, -1);
  EXPECT_EQ(j.geometric.words[0], 1.0F);
  EXPECT_EQ(j.geometric.candidate, Candidate::kLarger);
}

// (x + y + z)^2 - 1 (a = b = c = e = f = h = 1, j = -1) along +x from
// (px, py, pz) with px + py + pz = 1 - eps exactly (0x3F7FCB92 + 0x3268A71E +
// 0xA4CB4000): f(t) = (1 - eps + t)^2 - 1, roots eps - 2 and eps exactly. The
// kernel keeps t1 = eps (not < eps); the truth wants t > eps: no hit.
TEST(Taxonomy, GeomEpsBoundary) {
  const Judgement j = run(make({{1, 1, 1, 0, 1, 1, 0, 1, 0, -1}}, {{f(0x3F7FCB92u), f(0x3268A71Eu), f(0xA4CB4000u)}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kGeomEpsBoundary) << j.explanation;
  EXPECT_EQ(j.quads[0].larger_vs_eps, Sign::kZero);
  EXPECT_EQ(j.quads[0].exact_path, true);
  EXPECT_EQ(j.exact_kernel.index, 0);
  EXPECT_EQ(u(j.exact_kernel.words[0]), u(static_cast<float>(0.0008)));
  EXPECT_EQ(j.geometric.index, -1);
}

// x^2 - 2^42 from the origin: roots -2^21, 2^21; the kernel's candidate 2^21
// exceeds 1000000.125, so the scan keeps nothing; the truth hits at 2^21.
TEST(Taxonomy, GeomBeyondCap) {
  const Judgement j = run(make({{1, 0, 0, 0, 0, 0, 0, 0, 0, -0x1p42F}}, {{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kGeomBeyondCap) << j.explanation;
  EXPECT_EQ(j.geometric.words[0], 0x1p21F);
  EXPECT_EQ(j.exact_kernel.index, -1);
}

// The agreeing sphere with the 8-byte read and an odd word beyond y (the
// lp64-odd what-if): the estimate's sign bit flips, so y and the normal do.
TEST(Taxonomy, GeomNormalReversed) {
  Options o;
  o.profile.read = core::InvSqrtRead::kLp64;
  o.profile.beyond = 1;
  const Judgement j = run(make({kSphere}, kAlongX), o);
  EXPECT_EQ(j.cls, Class::kGeomNormalReversed) << j.explanation;
  EXPECT_EQ(u(j.exact_kernel.words[4]), 0x3F7F910Fu);  // +0.99830717
  EXPECT_NEAR(j.vs_geometric.normal_angle, M_PI, 1e-12);
  EXPECT_EQ(j.vs_exact.normal_angle, 0.0);
}

// Double root: sphere from (-5,1,0) along +x touches at t = 5, (0,1,0). The
// double bounds cannot certify disc == 0; binary128, where A, B, C and disc
// are exact (fast.hpp, exact_coeffs_q), does, without GMP; force_exact
// agrees. No divergence.
TEST(Taxonomy, TangentAgrees) {
  const vectors::Vector v = make({kSphere}, {{-5, 1, 0}, {1, 0, 0}});
  const Judgement j = run(v);
  EXPECT_EQ(j.cls, Class::kAgreesExactly) << j.explanation;
  EXPECT_EQ(j.quads[0].sign_disc, Sign::kZero);
  EXPECT_FALSE(j.quads[0].exact_path);
  Options exact;
  exact.force_exact = true;
  const Analysis e = analyze(v, exact);
  EXPECT_TRUE(e.quads[0].exact_path);
  EXPECT_EQ(e.quads[0].sign_disc, Sign::kZero);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(u(e.geometric.words[k]), u(j.geometric.words[k])) << k;
  EXPECT_EQ(j.geometric.words[0], 5.0F);
  EXPECT_EQ(j.geometric.words[5], 1.0F);
}

// Plane x = 0 and a ray inside it: A = B = C = 0.
TEST(Taxonomy, RayInSurface) {
  const Judgement j = run(make({{0, 0, 0, 0.5F, 0, 0, 0, 0, 0, 0}}, {{0, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(j.cls, Class::kAgreesExactly);
  EXPECT_TRUE(j.quads[0].ray_in_surface);
  EXPECT_EQ(j.geometric.index, -1);
}

// Cone x^2 + y^2 - z^2 hit at its apex: the gradient is exactly zero.
TEST(Taxonomy, SingularNormal) {
  const Judgement j = run(make({{1, 0, 0, 0, 1, 0, 0, -1, 0, 0}}, {{-1, 0, 0}, {1, 0, 0}}));
  // f(t) = (t-1)^2: double root at t = 1, the apex.
  EXPECT_EQ(j.geometric.words[0], 1.0F);
  EXPECT_FALSE(j.geometric.normal_defined);
  EXPECT_TRUE(core::is_nan(j.geometric.words[4]));
  EXPECT_EQ(u(j.exact_kernel.words[4]), 0u);
  EXPECT_NE(j.cls, Class::kUnexplained);
}

TEST(Taxonomy, Domain) {
  vectors::Vector v = make({kSphere}, kAlongX);
  v.num_quads = -1;
  v.quads.clear();
  EXPECT_EQ(run(v).cls, Class::kDomainCountNegative);
  v = make({kSphere}, kAlongX);
  v.num_quads = 51;
  EXPECT_EQ(judge(v, model_result(v)).cls, Class::kDomainCountAbove50);
  v = make({kSphere}, {{-3, 0, 0}, {1, NAN, 0}});
  EXPECT_EQ(run(v).cls, Class::kDomainNonFinite);
  v = make({{1, 0, 0, 0, 1, 0, 0, 1, 0, -INFINITY}}, kAlongX);
  EXPECT_EQ(run(v).cls, Class::kDomainNonFinite);
  EXPECT_FALSE(run(v).exact_kernel.defined);
}

// Every evaluated coefficient is scanned, the last of 50 quadrics too; the
// largest finite floats are finite; quadrics past num_quads are not read.
TEST(Taxonomy, DomainScansEveryEvaluatedCoefficient) {
  const vectors::Coeffs big{f(0x7F7FFFFFu), f(0xFF7FFFFFu), 0, 0, 1, 0, 0, 1, 0, -1};
  for (std::size_t x : {std::size_t{0}, std::size_t{17}, std::size_t{49}})
    for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k)
      for (std::uint32_t bad : {0x7F800000u, 0xFF800000u, 0x7FC00000u, 0xFFFFFFFFu, 0x7F800001u}) {
        vectors::Vector v = make({kSphere}, kAlongX);
        v.quads.assign(50, big);
        v.num_quads = 50;
        v.quads[x][k] = f(bad);
        EXPECT_EQ(run(v).cls, Class::kDomainNonFinite) << x << " " << k << " " << bad;
        v.quads[x][k] = big[k];
        EXPECT_NE(oracle::analyze(v).domain, Domain::kNonFinite) << x << " " << k;
      }
  vectors::Vector v = make({kSphere, kSphere}, kAlongX);
  v.quads[1][9] = f(0x7F800000u);
  v.num_quads = 1;
  EXPECT_EQ(oracle::analyze(v).domain, Domain::kOk);
  v.num_quads = 2;
  EXPECT_EQ(oracle::analyze(v).domain, Domain::kNonFinite);
}

TEST(Taxonomy, BackendMismatch) {
  const vectors::Vector v = make({kSphere}, kAlongX);
  vectors::Result r = model_result(v);
  r.words[1] = std::nextafter(r.words[1], 0.0F);
  const Judgement j = judge(v, r);
  EXPECT_EQ(j.cls, Class::kBackendMismatch);
  EXPECT_FALSE(j.backend_matches_model);
  EXPECT_EQ(j.vs_exact.words[1].ulps, 1u);
}

// The model run given to judge() is the one the result is compared with.
TEST(Taxonomy, GivenModelRunIsTheOneCompared) {
  const vectors::Vector v = make({kSphere}, kAlongX);
  core::Trace tr;
  core::Output out = core::evaluate(v.input(), {}, &tr);
  EXPECT_TRUE(judge(v, model_result(v), {}, out, tr).backend_matches_model);
  out.words[1] = std::nextafter(out.words[1], 0.0F);
  const Judgement j = judge(v, model_result(v), {}, out, tr);
  EXPECT_FALSE(j.backend_matches_model);
  EXPECT_EQ(j.cls, Class::kBackendMismatch);
}

// Subnormal and huge inputs stay exact: the sphere scaled by 2^-140 (a
// subnormal coefficient) gives the same hit.
TEST(Taxonomy, SubnormalCoefficients) {
  const float s = 0x1p-140F;
  const Judgement j = run(make({{s, 0, 0, 0, s, 0, 0, s, 0, -s}}, kAlongX));
  EXPECT_EQ(j.exact_kernel.words[0], 2.0F);
  EXPECT_EQ(j.geometric.words[4], -1.0F);
}


// x^2 - 2e19 x + 2e20 along +x from the origin: A = 1, B = -2e19, C = 2e20,
// all finite. B*B = 4e38 > FLT_MAX: disc = inf, ds = inf, t0 = -inf,
// t1 = +inf, so the kernel takes the far root +inf, which the scan drops: a
// miss. Exactly, disc > 0 and the smaller root is about 2e20 / 2e19 = 10 > eps:
// the near root, a hit at t ~ 10 (and (b) agrees). Before the overflow
// classes this was flip_eps_t0 with "(float overflow/NaN)" in the text.
TEST(Taxonomy, OverflowDisc) {
  const vectors::Coeffs q{1, 0, 0, -1e19F, 0, 0, 0, 0, 0, 2e20F};
  const Judgement j = run(make({q}, core::Ray{{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kOverflowDisc) << j.explanation;
  EXPECT_EQ(j.rounding, Class::kOverflowDisc);
  EXPECT_EQ(j.geometry, Class::kAgreesExactly);
  EXPECT_EQ(j.flip_quad, 0);
  EXPECT_EQ(j.kernel_index, -1);
  EXPECT_EQ(j.exact_kernel.index, 0);
  EXPECT_NEAR(j.exact_kernel.t, 10.0, 1e-3);
  EXPECT_NE(j.explanation.find("disc = B*B - 4*A*C"), std::string::npos) << j.explanation;
  EXPECT_NE(j.explanation.find("first non-finite: B*B"), std::string::npos) << j.explanation;
  EXPECT_FALSE(j.bound_bug) << j.bound_bug_reason;
}

// The sphere (x-5)^2 + y^2 + z^2 = 1 times s = 2^-70, from the origin along
// +x: A = s, B = -10 s, C = 24 s, disc = 4 s^2 = 2^-138 (subnormal, exact),
// ds = 2 s, t0 = 4, t1 = 6: a hit at (4, 0, 0), every value exact. There the
// gradient is (-s, 0, 0) and |n|^2 = s^2 = 2^-140, a subnormal, for the kernel
// and for (a): the fast inverse square root is far off there (docs/invsqrt.md:
// down to -0.99926 relative), so the normal is not unit.
TEST(Taxonomy, UnnormalisedNormalSubnormalNorm) {
  const float s = 0x1p-70F;
  const vectors::Coeffs q{s, 0, 0, -5 * s, s, 0, 0, s, 0, 24 * s};
  const Judgement j = run(make({q}, core::Ray{{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kGeomUnnormalisedNormal) << j.explanation;
  EXPECT_EQ(j.geometry, Class::kGeomUnnormalisedNormal);
  EXPECT_EQ(j.rounding, Class::kAgreesExactly) << j.explanation;
  EXPECT_EQ(j.exact_kernel.words[0], 4.0F);
  EXPECT_LT(j.vs_geometric.normal_length_error, -kNormalLengthTolerance);
  EXPECT_NE(j.explanation.find("kernel |n|^2 = 0x1p-140: subnormal"), std::string::npos) << j.explanation;
}

// The same sphere times s = 2^-80: disc = 4 s^2 = 2^-158 rounds to 0 in float,
// so the kernel sees a double root t = 10 s / 2 s = 5 and its gradient there
// is 5 s - 5 s = 0: |n|^2 = 0. (a) hits at t = 4 with gradient -s, whose
// square 2^-160 rounds to float 0 too: its normal is -s * invsqrt(0) =
// -2^-80 * 1.98e19, about -1.6e-5 long. Geometry first: the class is the
// unnormalised normal, the rounding part the double-root rounding.
TEST(Taxonomy, UnnormalisedNormalZeroNorm) {
  const float s = 0x1p-80F;
  const vectors::Coeffs q{s, 0, 0, -5 * s, s, 0, 0, s, 0, 24 * s};
  const Judgement j = run(make({q}, core::Ray{{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(j.cls, Class::kGeomUnnormalisedNormal) << j.explanation;
  EXPECT_EQ(j.rounding, Class::kRoundingOnly) << j.explanation;
  EXPECT_EQ(j.exact_kernel.words[0], 4.0F);
  EXPECT_NEAR(std::fabs(j.exact_kernel.words[4]), 0x1p-80 * 1.98177537e19, 1e-9);
  EXPECT_NE(j.explanation.find("kernel |n|^2 = 0x0p+0: zero"), std::string::npos) << j.explanation;
}

// The 20 x 20 sphere of AgreesExactly: its normal is 0.17% short, inside the
// tolerance derived from the inverse square root's accurate range.
TEST(Taxonomy, UnitSphereNormalIsWithinTheTolerance) {
  const Judgement j = run(make({kSphere}, kAlongX));
  EXPECT_LT(std::fabs(j.vs_geometric.normal_length_error), kNormalLengthTolerance);
  EXPECT_GT(std::fabs(j.vs_geometric.normal_length_error), kNormalLengthTolerance / 2);  // not a loose bound
  EXPECT_EQ(j.geometry, Class::kAgreesExactly);
}

}  // namespace
}  // namespace quadcheck::oracle
