// Hand-made vectors for core::evaluate, one per branch of the listing.
//
// Every expected word is derived in the comments from the listing's C
// semantics (binary32, round to nearest even, left-to-right evaluation, the
// integer constants 2 and 4 converted to float, `0.0008` a double). None was
// obtained by running the model. Unless a test says otherwise the ray is
// origin (0,0,0), direction (1,0,0) and quadrics come from poly(d, j, g, i):
// along the ray t^2 + 2d t + j, so A = 1, B = 2d, C = j (support.hpp).
#include <cmath>
#include <cstdint>
#include <limits>

#include "support.hpp"

namespace {

using namespace qc_test;
using core::Branch;
using core::Status;

// ---- A == 0 -----------------------------------------------------------------

// The plane x = 5 (a..h = 0, d = 1, j = -10): in exact terms 2t - 10 = 0 at
// t = 5, but the listing skips every quadric whose A is 0.
// A: a*dx*dx = 0*1*1 = +0, and every other term is a product with dy = dz = 0:
// A = +0. B = 2*(d*dx) = 2, C = j = -10.
TEST(CoreKernel, AZeroPositiveSkipsAPlane) {
  Scene s;
  s.add(Quad{}.set(layout::kD, 1.0F).set(layout::kJ, -10.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_EQ(tr.quads[0].branch, Branch::kAZero);
  EXPECT_BITS(tr.quads[0].A, 0x00000000u);
  EXPECT_BITS(tr.quads[0].B, 0x40000000u);   // 2
  EXPECT_BITS(tr.quads[0].C, 0xC1200000u);   // -10
  EXPECT_BITS(tr.quads[0].t_final, 0x00000000u);
  EXPECT_EQ(tr.index, -1);
  EXPECT_WORDS(out.words, miss_words());
}

// A == -0: a, b, c, e, f, h all -0. Each term of A is -0 (a product with a -0
// factor and non-negative others: -0*1*1, (2*-0)*1*0, (2*-0)*1*0, -0*0*0,
// (2*-0)*0*0, -0*0*0) and -0 + -0 = -0, so A = -0 = 0x80000000; -0 == 0.
TEST(CoreKernel, AMinusZeroSkips) {
  Scene s;
  Quad q;
  for (auto c : {layout::kA, layout::kB, layout::kC, layout::kE, layout::kF, layout::kH})
    q.set(c, -0.0F);
  q.set(layout::kD, 1.0F).set(layout::kJ, -10.0F);
  s.add(q);
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kAZero);
  EXPECT_BITS(tr.quads[0].A, 0x80000000u);
  EXPECT_WORDS(out.words, miss_words());
}

// A exactly 0 by cancellation: the hyperbolic cylinder x^2 - y^2 - 1 = 0
// (a = 1, e = -1, j = -1), ray origin (0,-2,0), direction (1,1,0), parallel to
// an asymptote. Exact: t^2 - (t-2)^2 - 1 = 4t - 5, a real hit at t = 1.25.
// A = 1*1*1 + (2*0)*1*1 + (2*0)*1*0 + (-1)*1*1 + ... = ((1 + 0) + 0) + -1 = +0
// (x + -x is +0 in round-to-nearest), + 0 + 0 = +0.
// B = 2*(a*px*dx + b*(...) + c*(...) + d*dx + e*py*dy + ...) = 2*((-1)*(-2)*1) = 4.
// C = a*px*px + ... + e*py*py + ... + j = (-1)*(-2)*(-2) + (-1) = -4 - 1 = -5.
TEST(CoreKernel, AZeroByCancellationSkipsARealHit) {
  Scene s;
  s.ray = {{0.0F, -2.0F, 0.0F}, {1.0F, 1.0F, 0.0F}};
  s.add(Quad{}.set(layout::kA, 1.0F).set(layout::kE, -1.0F).set(layout::kJ, -1.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kAZero);
  EXPECT_BITS(tr.quads[0].A, 0x00000000u);
  EXPECT_BITS(tr.quads[0].B, 0x40800000u);  // 4
  EXPECT_BITS(tr.quads[0].C, 0xC0A00000u);  // -5
  EXPECT_WORDS(out.words, miss_words());
}

// ---- disc < 0, tangent, behind ----------------------------------------------

// t^2 + 1 (d = 0, j = 1): B = 2*(+0) = +0, disc = 0*0 - (4*1)*1 = -4 < 0.
TEST(CoreKernel, NegativeDiscriminantMisses) {
  Scene s;
  s.add(poly(0.0F, 1.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kDiscNegative);
  EXPECT_BITS(tr.quads[0].disc, 0xC0800000u);  // -4
  EXPECT_WORDS(out.words, miss_words());
}

// Tangent: (t - 3)^2 = t^2 - 6t + 9 (d = -3, j = 9), g = 1.
// B = -6, C = 9, disc = 36 - 36 = +0, ds = sqrt(+0) = +0, -B = 6,
// t0 = (6 - 0)/2 = 3, t1 = (6 + 0)/2 = 3; t1 < 0.0008 no; t0 > 0.0008 yes: t0.
// Hit: pox = 0 + 3*1 = 3, poy = 0 + 3*0 = 0, poz = 0.
// n_x = 1*3 + 0*0 + 0*0 + -3 = +0; n_y = 0*3 + 0*0 + 0*0 + 1 = 1; n_z = +0.
// norm2 = 0 + 1 + 0 = 1, mod = calcInvSqRoot(1) = kR1.
// Normal = (+0*kR1, 1*kR1, +0*kR1) = (+0, kR1, +0); index 0 -> 0.0f.
TEST(CoreKernel, TangentRayHitsAtTheDoubleRoot) {
  Scene s;
  s.add(poly(-3.0F, 9.0F, 1.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kNearRoot);
  EXPECT_BITS(tr.quads[0].disc, 0x00000000u);
  EXPECT_BITS(tr.quads[0].ds, 0x00000000u);
  EXPECT_BITS(tr.quads[0].t0, 0x40400000u);
  EXPECT_BITS(tr.quads[0].t1, 0x40400000u);
  EXPECT_BITS(tr.norm2, 0x3F800000u);
  EXPECT_BITS(tr.mod.estimate, 0x3F7759DFu);
  EXPECT_WORDS(out.words, (Words{0x40400000u, 0x40400000u, 0, 0, 0, kR1, 0, 0}));
}

// Both roots behind: (t + 3)(t + 1) = t^2 + 4t + 3 (d = 2, j = 3).
// B = 4, C = 3, disc = 16 - 12 = 4, ds = 2, -B = -4,
// t0 = (-4 - 2)/2 = -3, t1 = (-4 + 2)/2 = -1 < 0.0008: skipped.
TEST(CoreKernel, BothRootsBehindMiss) {
  Scene s;
  s.add(poly(2.0F, 3.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kBehind);
  EXPECT_BITS(tr.quads[0].t0, 0xC0400000u);  // -3
  EXPECT_BITS(tr.quads[0].t1, 0xBF800000u);  // -1
  EXPECT_BITS(tr.quads[0].t_final, 0x00000000u);
  EXPECT_WORDS(out.words, miss_words());
}

// Origin inside: (t + 1)(t - 3) = t^2 - 2t - 3 (d = -1, j = -3).
// B = -2, C = -3, disc = 4 - (4*1)*(-3) = 4 - -12 = 16, ds = 4, -B = 2,
// t0 = (2 - 4)/2 = -1, t1 = (2 + 4)/2 = 3: t1 >= eps, t0 > eps no: t1.
// pox = 3, n_x = 3 + -1 = 2, n_y = n_z = +0, norm2 = 4,
// mod = calcInvSqRoot(4) = kR1 * 2^-1 (4 = 4^1), n_x * mod = kR1, +0 * mod = +0.
TEST(CoreKernel, OriginInsideTakesTheFarRoot) {
  Scene s;
  s.add(poly(-1.0F, -3.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot);
  EXPECT_BITS(tr.quads[0].disc, 0x41800000u);  // 16
  EXPECT_BITS(tr.quads[0].t0, 0xBF800000u);    // -1
  EXPECT_BITS(tr.quads[0].t1, 0x40400000u);    // 3
  EXPECT_BITS(tr.mod.result, kR1 - (1u << 23));
  EXPECT_WORDS(out.words, (Words{0x40400000u, 0x40400000u, 0, 0, kR1, 0, 0, 0}));
}

// Two roots in front: (t - 1)(t - 5) = t^2 - 6t + 5 (d = -3, j = 5).
// B = -6, C = 5, disc = 36 - 20 = 16, ds = 4, t0 = (6-4)/2 = 1, t1 = 5: t0.
// pox = 1, n_x = 1 + -3 = -2, norm2 = 4, mod = kR1/2, normal x = -kR1,
// normal y, z = +0 * (kR1/2) = +0.
constexpr Words kNearWords{0x3F800000u, 0x3F800000u, 0, 0, kMinusR1, 0, 0, 0};
TEST(CoreKernel, TwoRootsInFrontTakesTheNearRoot) {
  Scene s;
  s.add(poly(-3.0F, 5.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kNearRoot);
  EXPECT_BITS(tr.quads[0].t0, 0x3F800000u);
  EXPECT_BITS(tr.quads[0].t1, 0x40A00000u);
  EXPECT_BITS(tr.gradient[0], 0xC0000000u);
  EXPECT_WORDS(out.words, kNearWords);
}

// ---- The epsilon ------------------------------------------------------------
//
// Roots placed exactly at t0 = T and t1 = T + 2h with h = 2^-20, T near
// 0.0008 (in [2^-11, 2^-10), ulp 2^-34). a = 1, d = -(T + h), j = P - h^2 with
// P = fl((T + h)^2). Then, exactly:
//   T + h and T + 2h are representable (multiples of 2^-34 below 2^-10);
//   B = 2d = -2(T + h); B*B = 4P (power-of-two scaling is exact);
//   C = j = P - 2^-40, exact (P in [2^-21, 2^-20), ulp 2^-44);
//   disc = 4P - 4C = 4 * 2^-40 = 2^-38 (Sterbenz), ds = 2^-19 = 2h;
//   t0 = (2(T+h) - 2h)/2 = T, t1 = (2(T+h) + 2h)/2 = T + 2h.
// At t0: n_x = T + d = -h = -2^-20; at t1: n_x = h. norm2 = 2^-40 = 4^-20, so
// mod = kR1 * 2^20 and the normal's x word is -kR1 (t0) or +kR1 (t1).
// The precondition checks below recheck this arithmetic with plain floats.
constexpr float kH = 0x1p-20F;
Quad place_roots(float T) {
  volatile float vt = T;  // plain binary32 arithmetic, not the model
  const float u = vt + kH;
  const float P = u * u;
  const float j = P - 0x1p-40F;
  EXPECT_EQ(u - kH, T);
  EXPECT_EQ(P - j, 0x1p-40F);
  return poly(-u, j);
}
// floats around 0.0008
constexpr std::uint32_t kEpsF = 0x3A51B717u;     // float(0.0008), below the double 0.0008
constexpr std::uint32_t kEpsNext = 0x3A51B718u;  // the smallest float above it
constexpr std::uint32_t k2h = 0x8000u;            // 2h = 2^-19 = 2^15 ulps of T

Words hit_at(std::uint32_t t, std::uint32_t normal_x) {
  return Words{t, t, 0, 0, normal_x, 0, 0, 0};
}

// t1 = float(0.0008) = 0x3A51B717 < 0.0008 (double): behind, a miss; t0 below.
TEST(CoreKernel, FarRootAtFloatEpsilonCountsAsBelow) {
  Scene s;
  s.add(place_roots(core::from_bits(kEpsF - k2h)));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_BITS(tr.quads[0].t0, kEpsF - k2h);
  EXPECT_BITS(tr.quads[0].t1, kEpsF);
  EXPECT_BITS(tr.quads[0].disc, 0x2C800000u);  // 2^-38
  EXPECT_EQ(tr.quads[0].branch, Branch::kBehind);
  EXPECT_WORDS(out.words, miss_words());

  // eps=float: `t1 < float(0.0008)` is 0x3A51B717 < 0x3A51B717, false; t0 is
  // not > it either: the far root 0x3A51B717 is taken. The only input where
  // the two eps readings differ.
  core::Trace trf;
  const auto outf = s.eval(spec("eps=float"), &trf);
  EXPECT_EQ(trf.quads[0].branch, Branch::kFarRoot);
  EXPECT_WORDS(outf.words, hit_at(kEpsF, kR1));
}

// t1 = 0x3A51B718 > 0.0008: not behind; t0 below: the far root (both readings).
TEST(CoreKernel, FarRootJustAboveEpsilonIsTaken) {
  Scene s;
  s.add(place_roots(core::from_bits(kEpsNext - k2h)));
  for (const char* p : {"intended", "eps=float"}) {
    core::Trace tr;
    const auto out = s.eval(spec(p), &tr);
    EXPECT_BITS(tr.quads[0].t1, kEpsNext) << p;
    EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot) << p;
    EXPECT_WORDS(out.words, hit_at(kEpsNext, kR1)) << p;
  }
}

// t0 = 0x3A51B717 is not > 0.0008: the far root t1 = t0 + 2^-19 (both readings:
// as a float compare 0x3A51B717 > 0x3A51B717 is false too).
TEST(CoreKernel, NearRootAtFloatEpsilonIsNotTaken) {
  Scene s;
  s.add(place_roots(core::from_bits(kEpsF)));
  for (const char* p : {"intended", "eps=float"}) {
    core::Trace tr;
    const auto out = s.eval(spec(p), &tr);
    EXPECT_BITS(tr.quads[0].t0, kEpsF) << p;
    EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot) << p;
    EXPECT_WORDS(out.words, hit_at(kEpsF + k2h, kR1)) << p;
  }
}

// t0 = 0x3A51B718, the smallest float > 0.0008: the near root.
TEST(CoreKernel, NearRootJustAboveEpsilonIsTaken) {
  Scene s;
  s.add(place_roots(core::from_bits(kEpsNext)));
  for (const char* p : {"intended", "eps=float"}) {
    core::Trace tr;
    const auto out = s.eval(spec(p), &tr);
    EXPECT_BITS(tr.quads[0].t0, kEpsNext) << p;
    EXPECT_EQ(tr.quads[0].branch, Branch::kNearRoot) << p;
    EXPECT_WORDS(out.words, hit_at(kEpsNext, kMinusR1)) << p;
  }
}

// The constants themselves: 0.0008 rounds to 0x3A51B717, below the double
// (0x3A51B717 = 0.00079999997979...); 1000000.1 lies between 1000000.0625 and
// 1000000.125 (ulp 2^-4 in [2^19, 2^20)) and is nearer the latter (0.025 vs 0.0375).
TEST(CoreKernel, Constants) {
  EXPECT_BITS(core::kEpsilonAsFloat, kEpsF);
  EXPECT_LT(static_cast<double>(core::from_bits(kEpsF)), 0.0008);
  EXPECT_GT(static_cast<double>(core::from_bits(kEpsNext)), 0.0008);
  EXPECT_BITS(core::kInitialTFinal, 0x49742402u);
}

// ---- The nearest t and the index -------------------------------------------

// Tangent at R: a = 1, d = -R, j = fl(R*R). B = -2R, B*B = 4 fl(R^2) (exact
// scaling), 4*A*C = 4 fl(R^2): disc = +0, t0 = t1 = (2R - 0)/2 = R, near root.
// n_x = R + -R = +0; with g = 1: normal (+0, kR1, +0).
Quad tangent_at(float R, float g = 1.0F, float i = 0.0F) {
  volatile float vr = R;
  const float sq = vr * vr;
  return poly(-R, sq, g, i);
}

// t = 1000000.125 = float(1000000.1): not < the initial t_final: a miss.
// t = 1000000.0625, the float below: a hit.
TEST(CoreKernel, HitBeyondInitialNearestIsAMiss) {
  {
    Scene s;
    s.add(tangent_at(core::from_bits(0x49742402u)));
    core::Trace tr;
    const auto out = s.eval({}, &tr);
    EXPECT_EQ(tr.quads[0].branch, Branch::kNearRoot);
    EXPECT_BITS(tr.quads[0].t_final, 0x49742402u);
    EXPECT_EQ(tr.index, -1);
    EXPECT_WORDS(out.words, miss_words());
  }
  {
    Scene s;
    s.add(tangent_at(core::from_bits(0x49742401u)));
    const auto out = s.eval();
    EXPECT_WORDS(out.words, (Words{0x49742401u, 0x49742401u, 0, 0, 0, kR1, 0, 0}));
  }
}

// Two quadrics at the same t = 3: strict < keeps the first. Their normals
// differ (g = 1 gives (0, kR1, 0), i = 1 gives (0, 0, kR1)) so the words tell.
TEST(CoreKernel, EqualTFirstIndexWins) {
  Scene s;
  s.add(poly(0.0F, 1.0F));             // 0: disc < 0, t_finals[0] = 0
  s.add(tangent_at(3.0F, 1.0F, 0.0F)); // 1: t = 3
  s.add(tangent_at(3.0F, 0.0F, 1.0F)); // 2: t = 3
  const auto out = s.eval();
  // index 1 -> 1.0f = 0x3F800000
  EXPECT_WORDS(out.words, (Words{0x40400000u, 0x40400000u, 0, 0, 0, kR1, 0, 0x3F800000u}));
}

// The nearer of two: quadric 0 at t = 5, quadric 1 at t = 3 -> index 1, t = 3.
TEST(CoreKernel, NearestOfSeveralWins) {
  Scene s;
  s.add(tangent_at(5.0F, 0.0F, 1.0F));
  s.add(tangent_at(3.0F, 1.0F, 0.0F));
  s.add(tangent_at(4.0F, 0.0F, 1.0F));
  const auto out = s.eval();
  EXPECT_WORDS(out.words, (Words{0x40400000u, 0x40400000u, 0, 0, 0, kR1, 0, 0x3F800000u}));
}

// num_quads = 50, only the last hits: index 49 -> 49.0f = 0x42440000
// (49 = 1.53125 * 2^5: exponent 132 = 0x84, fraction 0.53125 = 0x440000 / 2^23).
TEST(CoreKernel, FiftyQuadricsLastHits) {
  Scene s;
  for (int k = 0; k < 49; ++k) s.add(poly(0.0F, 1.0F));  // disc < 0
  s.add(tangent_at(3.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_EQ(tr.evaluated, 50);
  EXPECT_EQ(tr.index, 49);
  EXPECT_WORDS(out.words, (Words{0x40400000u, 0x40400000u, 0, 0, 0, kR1, 0, 0x42440000u}));
}

// ---- num_quads ----------------------------------------------------------------

TEST(CoreKernel, ZeroQuadricsIsAMiss) {
  Scene s;
  s.add(tangent_at(3.0F));
  s.num_quads = 0;
  const auto out = s.eval();
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_WORDS(out.words, miss_words());
}

// Negative: both loops run zero times (defined C): the miss, flagged.
TEST(CoreKernel, NegativeCountIsAFlaggedMiss) {
  for (std::int32_t n : {-1, -50, std::numeric_limits<std::int32_t>::min()}) {
    Scene s;
    s.add(tangent_at(3.0F));  // would hit if evaluated
    // num_quads is set on the input: a negative Scene::num_quads means "count".
    core::KernelInput in = s.input();
    in.num_quads = n;
    const auto out = core::evaluate(in);
    EXPECT_EQ(out.status, Status::kCountNegative) << n;
    EXPECT_WORDS(out.words, miss_words()) << n;
  }
}

// Above 50 the listing indexes past its arrays: nothing is computed and
// nothing is read (an empty coefficient span is not "missing"); the output
// region is out_init, word 0 included.
TEST(CoreKernel, CountAboveFiftyIsNotEvaluated) {
  for (std::int32_t n : {51, 1000, std::numeric_limits<std::int32_t>::max()}) {
    core::KernelInput in = Scene{}.input();
    in.num_quads = n;
    in.coeffs = {};
    const auto out = core::evaluate(in);
    EXPECT_EQ(out.status, Status::kCountTooLarge) << n;
    EXPECT_WORDS(out.words, kOutInit) << n;
  }
}

TEST(CoreKernel, MissingCoefficientsAreACallerError) {
  Scene s;
  s.add(tangent_at(3.0F));
  core::KernelInput in = s.input();
  in.num_quads = 2;  // 20 coefficients needed, 10 given
  const auto out = core::evaluate(in);
  EXPECT_EQ(out.status, Status::kCoeffsMissing);
  EXPECT_WORDS(out.words, kOutInit);
}

// ---- The output region on a miss -------------------------------------------

// Word 0 = -1.0f, words 1-7 exactly out_init (NaN payload 0x7FC12345, -0,
// signalling NaNs, inf, a subnormal) under every preset: the final memcpy
// copies them from buff, which is a copy of arr.
TEST(CoreKernel, MissLeavesTheOutputRegionBitExact) {
  Scene s;
  s.add(poly(0.0F, 1.0F));
  for (const auto& p : core::kPresets) {
    const auto out = s.eval(p.profile);
    EXPECT_WORDS(out.words, miss_words()) << p.name;
  }
  // A buffer-shaped call gives the same.
  core::Buffer buf{};
  for (std::size_t k = 0; k < 8; ++k) buf[k] = core::from_bits(kOutInit[k]);
  buf[layout::kRayDirection] = 1.0F;
  const auto out = core::evaluate(core::input_from_buffer(buf, 0));
  EXPECT_WORDS(out.words, miss_words());
}

// ---- NaN and infinite coefficients ------------------------------------------

// A NaN coefficient makes A, B or C NaN (every coefficient a..i appears in B
// multiplied by something, j is added into C): disc is NaN, `disc < 0` is
// false, t0 and t1 are NaN, `t1 < 0.0008` and `t0 > 0.0008` are false, so
// t_finals[x] = t1 = NaN, and `NaN < t_final` is false: never selected.
TEST(CoreKernel, NaNCoefficientIsNeverSelected) {
  for (auto c : {layout::kA, layout::kD, layout::kG, layout::kJ}) {
    Scene s;
    Quad bad = tangent_at(2.0F);
    bad.set(c, core::from_bits(0x7FC00001u));
    s.add(bad);
    s.add(tangent_at(3.0F));  // the hit: index 1
    core::Trace tr;
    const auto out = s.eval({}, &tr);
    EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot) << c;
    EXPECT_TRUE(core::is_nan(tr.quads[0].t_final)) << hexf(tr.quads[0].t_final);
    EXPECT_EQ(tr.index, 1) << c;
    EXPECT_WORDS(out.words, (Words{0x40400000u, 0x40400000u, 0, 0, 0, kR1, 0, 0x3F800000u}));
  }
}

// j = +inf: C = +inf, disc = 36 - 4*1*inf = -inf < 0: skipped.
// j = -inf: C = -inf, disc = 36 - -inf = +inf, ds = +inf, -B = 6,
//   t0 = (6 - inf)/2 = -inf, t1 = (6 + inf)/2 = +inf: not behind, t0 not > eps,
//   t_finals = +inf, and +inf < 1000000.125 is false: never selected.
TEST(CoreKernel, InfiniteCoefficientIsNeverSelected) {
  const float inf = std::numeric_limits<float>::infinity();
  {
    Scene s;
    s.add(poly(-3.0F, inf));
    core::Trace tr;
    const auto out = s.eval({}, &tr);
    EXPECT_EQ(tr.quads[0].branch, Branch::kDiscNegative);
    EXPECT_BITS(tr.quads[0].disc, 0xFF800000u);
    EXPECT_WORDS(out.words, miss_words());
  }
  {
    Scene s;
    s.add(poly(-3.0F, -inf));
    core::Trace tr;
    const auto out = s.eval({}, &tr);
    EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot);
    EXPECT_BITS(tr.quads[0].t0, 0xFF800000u);
    EXPECT_BITS(tr.quads[0].t1, 0x7F800000u);
    EXPECT_BITS(tr.quads[0].t_final, 0x7F800000u);
    EXPECT_EQ(tr.index, -1);
    EXPECT_WORDS(out.words, miss_words());
  }
}

// g = +inf with dy = 0: g*dy = inf*0 is invalid. x86: the default NaN
// 0xFFC00000; s + NaN = that NaN (the NaN operand), B = 2*NaN = 0xFFC00000,
// disc and ds = 0xFFC00000; -B flips the sign: 0x7FC00000; -B - ds has two NaN
// operands and gives the first, 0x7FC00000, and so do t0 and t1.
// Canonical: every NaN is 0x7FC00000. The output is a miss either way.
TEST(CoreKernel, NaNEncodingInTheTrace) {
  Scene s;
  s.add(poly(-3.0F, 9.0F, std::numeric_limits<float>::infinity()));
  core::Trace tr;
  auto out = s.eval({}, &tr);
  EXPECT_BITS(tr.quads[0].B, 0xFFC00000u);
  EXPECT_BITS(tr.quads[0].ds, 0xFFC00000u);
  EXPECT_BITS(tr.quads[0].t0, 0x7FC00000u);
  EXPECT_BITS(tr.quads[0].t1, 0x7FC00000u);
  EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot);
  EXPECT_WORDS(out.words, miss_words());

  core::Trace trc;
  out = s.eval(spec("nan=canonical"), &trc);
  EXPECT_BITS(trc.quads[0].B, 0x7FC00000u);
  EXPECT_BITS(trc.quads[0].ds, 0x7FC00000u);
  EXPECT_BITS(trc.quads[0].t0, 0x7FC00000u);
  EXPECT_WORDS(out.words, miss_words());
}

// A NaN ray component reaches B in every quadric (px in a*px*dx, py in
// e*py*dy, pz in h*pz*dz, dx in d*dx, dy in g*dy, dz in i*dz): nothing hits.
TEST(CoreKernel, NaNRayIsAMiss) {
  for (std::size_t k = 0; k < 6; ++k) {
    Scene s;
    s.add(tangent_at(3.0F));
    float* r = k < 3 ? &s.ray.origin[k] : &s.ray.direction[k - 3];
    *r = core::from_bits(0x7FC00000u);
    EXPECT_WORDS(s.eval().words, miss_words()) << k;
  }
}

// ---- NaN reaching the output: an overflowing gradient -------------------------

// Roots 1 and 5 (d = -3, j = 5) with g = 2^100: g only meets dy = 0 and py = 0
// in A, B, C (2^100*0 = 0), so the hit is t = 1 as in kNearWords. Gradient
// (-2, 2^100, +0); norm2 = (4 + 2^200 -> inf) + 0 = +inf.
// calcInvSqRoot(inf), 32-bit read: F = 0x7F800000, y0 = 0x5F3759DF - 0x3FC00000
// = 0x1F7759DF > 0; n*0.5 = inf; inf*y0 = inf; inf*y0 = inf; 1.5 - inf = -inf;
// y0 * -inf = -inf. Normal: -2 * -inf = +inf, 2^100 * -inf = -inf,
// +0 * -inf = invalid: x86 default NaN 0xFFC00000, canonical 0x7FC00000.
// With an odd word beyond y (LP64): y0 = 0x5F3759DF - 0xBFC00000 = 0x9F7759DF
// < 0; inf*y0 = -inf; -inf*y0 = +inf; 1.5 - inf = -inf; y0 * -inf = +inf:
// normal (-inf, +inf, NaN).
TEST(CoreKernel, NaNInTheNormalFollowsTheProfile) {
  Scene s;
  s.add(poly(-3.0F, 5.0F, 0x1p100F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_BITS(tr.norm2, 0x7F800000u);
  EXPECT_BITS(tr.mod.estimate, 0x1F7759DFu);
  EXPECT_BITS(tr.mod.result, 0xFF800000u);
  const Words x86{0x3F800000u, 0x3F800000u, 0, 0, 0x7F800000u, 0xFF800000u, 0xFFC00000u, 0};
  EXPECT_WORDS(out.words, x86);
  Words canon = x86;
  canon[6] = 0x7FC00000u;
  EXPECT_WORDS(s.eval(spec("nan=canonical")).words, canon);
  EXPECT_WORDS(s.eval(spec("hw-ftz")).words, canon);  // even beyond: as int32 for F >= 0
  const Words odd{0x3F800000u, 0x3F800000u, 0, 0, 0xFF800000u, 0x7F800000u, 0xFFC00000u, 0};
  EXPECT_WORDS(s.eval(spec("lp64-odd")).words, odd);
}

// A hit point that overflows: the cylinder y^2 + z^2 = 4 (e = h = 1, j = -4),
// origin (0, -0.5, 0) inside it, direction (2^127, 1, 0). a, b, c, d = 0 meet
// dx only in finite products (0*2^127, 0*(0*1 + 2^127*-0.5)), so
// A = 1*1*1 = 1, B = 2*((1*-0.5)*1) = -1, C = (1*-0.5)*-0.5 + -4 = -3.75,
// disc = 1 - 4*(-3.75) = 16, ds = 4, t0 = (1 - 4)/2 = -1.5, t1 = 5/2: the far root.
// pox = 0 + 2.5*2^127 = +inf (1.25*2^128 > FLT_MAX), poy = -0.5 + 2.5 = 2, poz = +0.
// Every gradient row starts with a coefficient 0 times pox: 0*inf is invalid,
// the x86 default NaN 0xFFC00000, which each later add passes on; norm2 is
// that NaN. calcInvSqRoot(0xFFC00000): the 32-bit read sees a negative int,
// y0 = 0x5F3759DF - 0xFFE00000 = 0x5F5759DF (mod 2^32); an even LP64 word gives
// 0x5F3759DF - 0x7FE00000 = 0xDF5759DF; the result is the NaN either way.
// hw-ftz (canonical NaN 0x7FC00000, even word): 0x5F3759DF - 0x3FE00000 = 0x1F5759DF.
// Normal words NaN*NaN: 0xFFC00000 (x86), 0x7FC00000 (canonical).
// (A first version of this test used radius 1, t = 1.5: 1.5*2^127 is finite,
// and the test failed as it should.)
TEST(CoreKernel, OverflowingPointGivesNaNNormal) {
  Scene s;
  s.ray = {{0.0F, -0.5F, 0.0F}, {0x1p127F, 1.0F, 0.0F}};
  s.add(Quad{}.set(layout::kE, 1.0F).set(layout::kH, 1.0F).set(layout::kJ, -4.0F));
  core::Trace tr;
  const auto out = s.eval({}, &tr);
  EXPECT_EQ(tr.quads[0].branch, Branch::kFarRoot);
  EXPECT_BITS(tr.quads[0].B, 0xBF800000u);   // -1
  EXPECT_BITS(tr.quads[0].C, 0xC0700000u);   // -3.75
  EXPECT_BITS(tr.quads[0].disc, 0x41800000u);  // 16
  EXPECT_BITS(tr.quads[0].t1, 0x40200000u);  // 2.5
  EXPECT_BITS(tr.norm2, 0xFFC00000u);
  EXPECT_BITS(tr.mod.estimate, 0x5F5759DFu);
  EXPECT_WORDS(out.words, (Words{0x40200000u, 0x7F800000u, 0x40000000u, 0, 0xFFC00000u,
                                 0xFFC00000u, 0xFFC00000u, 0}));
  core::Trace tr2;
  const auto hw = s.eval(spec("hw-ftz"), &tr2);
  // Canonical NaNs are positive: norm2 = 0x7FC00000, and the even LP64 read
  // gives 0x5F3759DF - 0x3FE00000 = 0x1F5759DF. (This expectation was first
  // written as 0xDF5759DF, carrying the x86 sign over; the model was right.)
  EXPECT_BITS(tr2.norm2, 0x7FC00000u);
  EXPECT_BITS(tr2.mod.estimate, 0x1F5759DFu);
  core::Profile lp64_x86 = spec("read=lp64");
  core::Trace tr3;
  s.eval(lp64_x86, &tr3);
  EXPECT_BITS(tr3.mod.estimate, 0xDF5759DFu);  // x86: norm2 0xFFC00000, even word
  EXPECT_WORDS(hw.words, (Words{0x40200000u, 0x7F800000u, 0x40000000u, 0, 0x7FC00000u,
                                0x7FC00000u, 0x7FC00000u, 0}));
}

// ---- The inverse square root's read, through the kernel -----------------------

// kNearWords' normal is (-2, +0, +0) * calcInvSqRoot(4). The LP64 read adds
// bit 0 of the word beyond y as bit 31 of i >> 1: odd flips the estimate's
// sign, and the Newton step (y*y, then y * (1.5 - ...)) keeps it, so the
// normal becomes (+kR1, -0, -0) (+0 * negative = -0). Bits 1-31 of the
// beyond word never matter; an even word gives the 32-bit result (F >= 0).
TEST(CoreKernel, BeyondParityFlipsTheNormal) {
  Scene s;
  s.add(poly(-3.0F, 5.0F));
  const Words flipped{0x3F800000u, 0x3F800000u, 0, 0, kR1, 0x80000000u, 0x80000000u, 0};
  for (std::uint32_t beyond : {0u, 2u, 0x12345678u, 0xFFFFFFFEu, 0x80000000u}) {
    core::Profile p = spec("read=lp64");
    p.beyond = beyond;
    EXPECT_WORDS(s.eval(p).words, kNearWords) << std::hex << beyond;
  }
  for (std::uint32_t beyond : {1u, 3u, 0xFFFFFFFFu, 0xDEADBEEFu, 0x80000001u}) {
    core::Profile p = spec("read=lp64");
    p.beyond = beyond;
    EXPECT_WORDS(s.eval(p).words, flipped) << std::hex << beyond;
  }
  EXPECT_WORDS(s.eval(spec("lp64-odd")).words, flipped);
  // The int32 read ignores `beyond`.
  core::Profile p32 = spec("read=int32");
  p32.beyond = 1;
  EXPECT_WORDS(s.eval(p32).words, kNearWords);
}

// ---- Subnormals -----------------------------------------------------------------

// A subnormal discriminant. a = 2^-62, d = -2^-61, j = 2^-60 - 2^-70
// (= 0x1.ff8p-61, exact), g = 1. A = 2^-62, B = 2*(-2^-61) = -2^-60,
// C = j; B*B = 2^-120; 4*A = 2^-60, (4*A)*C = 2^-120 - 2^-130 (normal);
// disc = 2^-130 = 0x00080000, subnormal.
// IEEE: ds = 2^-65, -B = 2^-60, 2A = 2^-61,
//   t0 = (2^-60 - 2^-65)/2^-61 = 2 - 2^-4 = 1.9375 (0x3FF80000), t1 = 2.0625.
//   pox = 1.9375, n_x = 2^-62*1.9375 + 0 + 0 + -2^-61 = -2^-66, n_y = 1, n_z = +0;
//   norm2 = (2^-132 + 1 -> 1) + 0 = 1, mod = kR1;
//   normal x = -2^-66 * kR1 = bits 0x3F7F910F - (66 << 23) with the sign = 0x9E7F910F.
// FTZ: disc is flushed to +0, ds = 0, t0 = t1 = 2^-60/2^-61 = 2 (near root);
//   pox = 2, n_x = 2^-61 - 2^-61 = +0: normal (+0, kR1, +0).
TEST(CoreKernel, SubnormalDiscriminantIeeeVersusFtz) {
  Scene s;
  s.add(Quad{}.set(layout::kA, 0x1p-62F).set(layout::kD, -0x1p-61F).set(layout::kJ, 0x1.ff8p-61F)
            .set(layout::kG, 1.0F));
  core::Trace tr;
  const auto ieee = s.eval({}, &tr);
  EXPECT_BITS(tr.quads[0].disc, 0x00080000u);
  EXPECT_BITS(tr.quads[0].ds, 0x1F000000u);  // 2^-65: exponent 62
  EXPECT_WORDS(ieee.words, (Words{0x3FF80000u, 0x3FF80000u, 0, 0, 0x9E7F910Fu, kR1, 0, 0}));
  core::Trace trf;
  const auto ftz = s.eval(spec("sub=ftz"), &trf);
  EXPECT_BITS(trf.quads[0].disc, 0x00000000u);
  EXPECT_WORDS(ftz.words, (Words{0x40000000u, 0x40000000u, 0, 0, 0, kR1, 0, 0}));
  // The hardware preset agrees with FTZ here (no NaN, even beyond word).
  EXPECT_WORDS(s.eval(spec("hw-ftz")).words, (Words{0x40000000u, 0x40000000u, 0, 0, 0, kR1, 0, 0}));
}

// Subnormal coefficients: a = 2^-140 (0x00000200), d = -2^-139 (0x80000400), g = 1.
// IEEE: A = 2^-140 != 0; B = 2*(-2^-139) = -2^-138; C = +0;
//   disc = (2^-276 -> +0) - (4*2^-140)*0 = +0, ds = +0;
//   t0 = t1 = 2^-138 / 2^-139 = 2 (near root); pox = 2,
//   n_x = 2^-140*2 + 0 + 0 + -2^-139 = +0, n_y = 1: normal (+0, kR1, +0).
// FTZ: a is read as +0, so A = +0: skipped, a miss.
TEST(CoreKernel, SubnormalCoefficientIeeeVersusFtz) {
  Scene s;
  s.add(Quad{}.set(layout::kA, core::from_bits(0x00000200u))
            .set(layout::kD, core::from_bits(0x80000400u))
            .set(layout::kG, 1.0F));
  core::Trace tr;
  EXPECT_WORDS(s.eval({}, &tr).words, (Words{0x40000000u, 0x40000000u, 0, 0, 0, kR1, 0, 0}));
  EXPECT_BITS(tr.quads[0].A, 0x00000200u);
  EXPECT_BITS(tr.quads[0].B, 0x80000800u);
  core::Trace trf;
  EXPECT_WORDS(s.eval(spec("sub=ftz"), &trf).words, miss_words());
  EXPECT_EQ(trf.quads[0].branch, Branch::kAZero);
}

// FTZ and canonical NaNs leave a computation on normal numbers alone:
// kNearWords under every preset except the odd-beyond one.
TEST(CoreKernel, NormalNumbersAreTheSameUnderEveryPresetButOdd) {
  Scene s;
  s.add(poly(-3.0F, 5.0F));
  for (const auto& p : core::kPresets) {
    if (p.profile.read == core::InvSqrtRead::kLp64 && (p.profile.beyond & 1u)) continue;
    EXPECT_WORDS(s.eval(p.profile).words, kNearWords) << p.name;
  }
}

}  // namespace
