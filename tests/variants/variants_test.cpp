// tests/variants: the kernel variants against the core, the oracle and a hand
// count of the listing's operators (docs/variants.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/gate/gate_set.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/variants/table.hpp"
#include "quadcheck/variants/variants.hpp"
#include "quadcheck/vectors/io.hpp"

namespace core = quadcheck::core;
namespace qv = quadcheck::variants;

namespace {

__extension__ typedef unsigned __int128 U128;

const qv::Spec& spec(const char* name) {
  const qv::Variant* v = qv::find_variant(name);
  if (!v) throw std::invalid_argument(name);
  return v->spec;
}

bool same_output(const core::Output& a, const core::Output& b) {
  if (a.status != b.status) return false;
  for (std::size_t k = 0; k < a.words.size(); ++k)
    if (!core::same_bits(a.words[k], b.words[k])) return false;
  return true;
}

std::vector<qv::VectorSet> sets() {
  std::vector<qv::VectorSet> s;
  s.push_back(qv::default_set());
  for (const char* f : {"cancellation", "a_near_zero", "random_bits", "subnormal", "roots_near_eps"})
    s.push_back(qv::stress_set(f, 300, 7));
  s.push_back(qv::VectorSet{"gate", quadcheck::gate::make_gate_set(1).vectors});  // each vector tells one thing apart
  return s;
}

}  // namespace

// The listing variant is the core, word for word, under every preset, one call
// at a time and through evaluate_many (default set, gate set, stress families).
TEST(Variants, ListingIsTheCoreBitForBit) {
  const auto all = sets();
  for (const char* preset : {"intended", "csim-lp64", "lp64-odd", "hw-ftz", "hw-ftz-float-eps"}) {
    const core::Profile p = *core::find_preset(preset);
    for (const auto& set : all) {
      const auto in = qv::inputs(set);
      std::vector<core::Output> many(in.size());
      qv::evaluate_many(in, spec("listing"), p, many);
      for (std::size_t i = 0; i < in.size(); ++i) {
        const core::Output want = core::evaluate(in[i], p);
        ASSERT_TRUE(same_output(qv::evaluate(in[i], spec("listing"), p), want)) << preset << " " << set.vectors[i].id;
        ASSERT_TRUE(same_output(many[i], want)) << preset << " " << set.vectors[i].id;
      }
    }
  }
}

// Hoisting keeps the listing's C bit for bit (computed once per image by
// core::quadratic_c), and the image's rays of the default set agree with the
// one-call path.
TEST(Variants, HoistedCIsTheListingsC) {
  const auto set = qv::default_set();
  using A = qv::FloatOps<core::Arith<core::Subnormals::kIeee, core::NanMode::kX86>>;
  std::size_t checked = 0;
  for (const auto& v : set.vectors)
    for (const auto& q : v.quads) {
      const auto h = qv::hoist_quadric<A>(q.data(), v.ray.origin);
      ASSERT_TRUE(core::same_bits(h.C, core::quadratic<A>(q.data(), v.ray).C)) << v.id;
      ++checked;
    }
  EXPECT_GT(checked, 1000U);
  const auto in = qv::inputs(set);
  std::vector<core::Output> many(in.size());
  qv::evaluate_many(in, spec("hoist"), {}, many);
  for (std::size_t i = 0; i < in.size(); ++i)
    ASSERT_TRUE(same_output(many[i], qv::evaluate(in[i], spec("hoist")))) << set.vectors[i].id;
}

// The operators of one quadric and of the hit, counted by hand in the listing
// (paper, appendix): A 15 mul 5 add; B 19 mul 11 add; C 21 mul 9 add; disc 3
// mul 1 sub; 2*A 1 mul; t0, t1 1 sub 1 add 2 div; sqrt; -B; compares A == 0,
// disc < 0, t1 < eps, t0 > eps and the scan's < and !=. The hit: point 3 mul
// 3 add; gradient 9 mul 9 add; |n|^2 3 mul 2 add; calcInvSqRoot 4 mul 1 sub;
// normal 3 mul; the index converted to float.
TEST(Variants, ListingOperatorCountsMatchAHandCount) {
  const qv::Datapath d = qv::datapath_counts(spec("listing"), {});
  EXPECT_EQ(d.per_quad, (qv::OpCounts{.add = 28, .mul = 59, .div = 2, .sqrt = 1, .cmp = 6, .neg = 1, .cvt = 0}));
  EXPECT_EQ(d.per_hit, (qv::OpCounts{.add = 15, .mul = 22, .div = 0, .sqrt = 0, .cmp = 0, .neg = 0, .cvt = 1}));
  EXPECT_EQ(d.per_image_quad, qv::OpCounts{});
  // Hoisting: per ray A (15 mul 5 add) and B = 2 (g . d) (4 mul 2 add); per
  // image and quadric C (21 mul 9 add) and the half gradient (9 mul 9 add).
  const qv::Datapath h = qv::datapath_counts(spec("hoist"), {});
  EXPECT_EQ(h.per_quad.mul, 59 - 55 + 15 + 4);
  EXPECT_EQ(h.per_quad.add, 28 - 25 + 5 + 2);
  EXPECT_EQ(h.per_image_quad, (qv::OpCounts{.add = 18, .mul = 30}));
  // The second Newton step: n/2 and the step again.
  const qv::Datapath n2 = qv::datapath_counts(spec("newton2"), {});
  EXPECT_EQ(n2.per_hit.mul, 22 + 4);
  EXPECT_EQ(n2.per_hit.add, 15 + 1);
  // A correctly rounded 1/sqrt: a sqrt and a division instead of 4 mul and a sub.
  const qv::Datapath cr = qv::datapath_counts(spec("cr-rsqrt"), {});
  EXPECT_EQ(cr.per_hit, (qv::OpCounts{.add = 14, .mul = 18, .div = 1, .sqrt = 1, .cvt = 1}));
}

// Executed counts: a ray that hits a sphere runs every operator of the
// quadric's datapath once, and the hit once.
TEST(Variants, ExecutedCountsOfAHitAreTheDatapath) {
  qv::VectorSet s{"one", {}};
  quadcheck::vectors::Vector v;
  v.id = "sphere";
  v.num_quads = 1;
  v.quads = {{1, 0, 0, 0, 1, 0, 0, 1, 0, -1}};
  v.ray = {{0, 0, -5}, {0, 0, 1}};
  s.vectors = {v};
  const std::vector<const qv::Variant*> which{qv::find_variant("listing")};
  const qv::Table t = qv::measure(std::span(&s, 1), which, {}, "intended", 1);
  ASSERT_EQ(t.rows.size(), 1U);
  qv::OpCounts want = t.rows[0].per_quad;
  want += t.rows[0].per_hit;
  EXPECT_EQ(t.rows[0].per_test, want);
  EXPECT_EQ(t.rows[0].t.n, 1U);
}

// 1/sqrt computed in double and rounded to float is correctly rounded: every
// float of [1, 4) checked exactly (integer arithmetic) against the midpoints
// around its result; every positive float scales to one of these by a power
// of 4, which scales the double computation and the result exactly.
TEST(Variants, CorrectlyRoundedRsqrtOnTwoBinades) {
  using A = qv::FloatOps<core::Arith<core::Subnormals::kIeee, core::NanMode::kX86>>;
  std::uint64_t bad = 0;
  for (std::uint32_t u = core::bits(1.0F); u < core::bits(4.0F); ++u) {
    const float x = core::from_bits(u);
    const float r = A::rsqrt(x);
    const auto X = static_cast<U128>(std::ldexp(static_cast<double>(x), 23));  // x = X 2^-23
    auto mid = [](float a, float b) {  // (a + b) / 2 = M 2^-26, exact in double
      return static_cast<U128>(std::ldexp((static_cast<double>(a) + b) / 2, 26));
    };
    const U128 lo = mid(r, std::nextafter(r, 0.0F)), hi = mid(r, std::nextafter(r, 2.0F));
    const U128 one = static_cast<U128>(1) << (52 + 23);  // 1 = 2^75 2^-75
    // lo^2 x < 1 < hi^2 x, with m^2 x = M^2 X 2^-75
    if (!(lo * lo * X < one && one < hi * hi * X)) ++bad;
  }
  EXPECT_EQ(bad, 0U);
}

// The double variant agrees with the oracle to the float rounding on
// well-conditioned vectors: against reference (a), the listing's algorithm in
// exact arithmetic, the same hit and index, t and the point within one ulp;
// where (a) is the geometric truth's hit, the normal (correctly rounded
// 1/sqrt in double) within two ulps of the exact unit normal (b).
TEST(Variants, DoubleAgreesWithTheOracle) {
  const auto s = qv::stress_set("typical", 400, 3);
  quadcheck::oracle::Options opt;
  std::size_t hits = 0, normals = 0;
  double worst_listing_normal = 0;
  for (const auto& v : s.vectors) {
    const quadcheck::oracle::Analysis an = quadcheck::oracle::analyze(v, opt);
    if (an.domain != quadcheck::oracle::Domain::kOk) continue;
    const core::Output d = qv::evaluate(v.input(), spec("double"));
    const auto ma = quadcheck::oracle::metrics(d.words, an.exact_kernel);
    ASSERT_TRUE(ma.hit_agrees) << v.id;
    if (!d.hit()) continue;
    ++hits;
    ASSERT_TRUE(ma.index_agrees) << v.id;
    for (std::size_t k = 0; k < 4; ++k) EXPECT_LE(ma.words[k].ulps, 1U) << v.id << " word " << k;
    if (!an.geometric.defined || !an.geometric.normal_defined ||
        !core::same_bits(an.geometric.words[7], an.exact_kernel.words[7]) ||
        !core::same_bits(an.geometric.words[0], an.exact_kernel.words[0]))
      continue;
    ++normals;
    const auto mb = quadcheck::oracle::metrics(d.words, an.geometric);
    for (std::size_t k = 4; k < 7; ++k) EXPECT_LE(mb.words[k].ulps, 2U) << v.id << " word " << k;
    const auto ml = quadcheck::oracle::metrics(core::evaluate(v.input()).words, an.geometric);
    for (std::size_t k = 4; k < 7; ++k) worst_listing_normal = std::max(worst_listing_normal, ml.words[k].bits);
  }
  EXPECT_GT(hits, 150U);
  EXPECT_GT(normals, 100U);
  // The listing's normal carries the fast inverse sqrt's error (up to 1.75e-3
  // relative, docs/invsqrt.md): thousands of ulps.
  EXPECT_GT(worst_listing_normal, 10.0);
}

// The far root: -(x^2 + y^2 + z^2) + 1 = 0 (A < 0) from z = -5 along +z meets
// the surface at t = 4 and 6; the listing keeps 6, far-root 4.
TEST(Variants, FarRootFixedForNegativeA) {
  quadcheck::vectors::Vector v;
  v.num_quads = 1;
  v.quads = {{-1, 0, 0, 0, -1, 0, 0, -1, 0, 1}};
  v.ray = {{0, 0, -5}, {0, 0, 1}};
  EXPECT_EQ(qv::evaluate(v.input(), spec("listing")).words[0], 6.0F);
  EXPECT_EQ(qv::evaluate(v.input(), spec("far-root")).words[0], 4.0F);
  EXPECT_EQ(qv::evaluate(v.input(), spec("fixed")).words[0], 4.0F);
  EXPECT_EQ(qv::evaluate(v.input(), spec("fixed-double")).words[0], 4.0F);
}

// A plane, z - 1 = 0 (i = 0.5, j = -1), from z = -5 along +z: the listing
// skips it (A == 0), planes hits at t = 6 with the normal (0, 0, 1).
TEST(Variants, PlanesHandled) {
  quadcheck::vectors::Vector v;
  v.num_quads = 1;
  v.quads = {{0, 0, 0, 0, 0, 0, 0, 0, 0.5F, -1}};
  v.ray = {{0, 0, -5}, {0, 0, 1}};
  EXPECT_FALSE(qv::evaluate(v.input(), spec("listing")).hit());
  const core::Output o = qv::evaluate(v.input(), spec("planes"));
  ASSERT_TRUE(o.hit());
  EXPECT_EQ(o.words[0], 6.0F);
  EXPECT_EQ(o.words[3], 1.0F);
  EXPECT_NEAR(o.words[6], 1.0F, 2e-3F);  // the fast inverse sqrt
  EXPECT_EQ(qv::evaluate(v.input(), spec("fixed")).words[6], 1.0F);
  // Behind the origin: no hit.
  v.ray.direction = {0, 0, -1};
  EXPECT_FALSE(qv::evaluate(v.input(), spec("planes")).hit());
}

// Stable roots: x^2 - 2x + j = 0 from the origin along x (A = 1, B = -2, C = j
// exact) has the small root t0 = 1 - sqrt(1 - j), beyond eps for j >= 0.002.
// The listing forms it as (2 - sqrt(4 - 4j)) / 2: cancellation; the stable
// form 2C / (2 + sqrt(disc)) keeps it within two ulps.
TEST(Variants, StableRootsRemoveCancellation) {
  qv::VectorSet s{"small-root", {}};
  for (int k = 0; k < 200; ++k) {
    quadcheck::vectors::Vector v;
    v.id = "j" + std::to_string(k);
    v.num_quads = 1;
    const float j = static_cast<float>(0.002 * std::pow(250.0, k / 199.0));  // 0.002 .. 0.5
    v.quads = {{1, 0, 0, -1, 0, 0, 0, 0, 0, j}};
    v.ray = {{0, 0, 0}, {1, 0, 0}};
    s.vectors.push_back(v);
  }
  const std::vector<const qv::Variant*> which{qv::find_variant("listing"), qv::find_variant("stable-roots")};
  const qv::Table t = qv::measure(std::span(&s, 1), which, {}, "intended", 2);
  ASSERT_EQ(t.rows[0].t.n, 200U);
  ASSERT_EQ(t.rows[1].t.n, 200U);
  EXPECT_LE(t.rows[1].t.max, std::log2(3.0));  // 2 ulps
  EXPECT_GT(t.rows[0].t.max, 6.0);             // more than 63 ulps
}

// The bench file: a row missing, or not Google Benchmark output, is bad input.
TEST(Variants, BenchFileErrors) {
  qv::Table t;
  auto row = [](const char* v) {
    qv::Row r;
    r.variant = v;
    r.set = "default";
    return r;
  };
  t.rows.push_back(row("listing"));
  const std::string f = testing::TempDir() + "/bench.json";
  {
    std::FILE* o = std::fopen(f.c_str(), "w");
    std::fputs(R"({"benchmarks":[{"name":"BM_Variant/listing/default","run_type":"iteration","items_per_second":1e8}]})", o);
    std::fclose(o);
  }
  qv::add_times(t, f);
  ASSERT_TRUE(t.rows[0].ns_per_test);
  EXPECT_DOUBLE_EQ(*t.rows[0].ns_per_test, 10.0);
  t.rows.push_back(row("double"));
  EXPECT_THROW(qv::add_times(t, f), quadcheck::vectors::InputError);
  {
    std::FILE* o = std::fopen(f.c_str(), "w");
    std::fputs("[1,2", o);
    std::fclose(o);
  }
  EXPECT_THROW(qv::add_times(t, f), quadcheck::vectors::InputError);
}
