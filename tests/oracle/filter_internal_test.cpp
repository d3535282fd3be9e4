// Internal pieces of the certified filter (oracle/src/fast.hpp), against
// plainer spellings of the same thing, bit for bit.
//
// Stage 1 on SIMD lanes (oracle/src/stage1_simd.cpp) against
// the scalar stage1<double> (oracle/src/fast.hpp), bit for bit, on every
// Highway target this machine runs: generated scenes (every family, 1 to 50
// quadrics, so every lane position and the padding are exercised) and
// random finite bit patterns over the whole float range, subnormals
// included. A lane that differed in one bit would change a bound, a
// decision or a reported QuadInfo value.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "exact.hpp"
#include "fast.hpp"
#include "hwy/targets.h"
#include "internal.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace qo = quadcheck::oracle;
namespace qd = quadcheck::oracle::detail;
namespace qv = quadcheck::vectors;

namespace {

class FilterInternal : public ::testing::Test {
 protected:
  void TearDown() override { hwy::SetSupportedTargetsForTest(0); }
};

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Every lane of stage1_lanes against the scalar sums; the count of lanes checked.
std::size_t check(const qv::Vector& v) {
  const std::size_t n = static_cast<std::size_t>(v.num_quads);
  if (n == 0) return 0;
  qd::Stage1Lanes lanes;
  qd::stage1_lanes(v.quads.front().data(), n, v.ray, &lanes);
  for (std::size_t x = 0; x < n; ++x) {
    const qd::Stage1<double> s = qd::stage1<double>(v.quads[x].data(), v.ray);
    const qd::Stage1<double> l = lanes.at(x);
    const double want[] = {s.A, s.MA, s.B, s.MB, s.C, s.MC, s.D, s.X};
    const double got[] = {l.A, l.MA, l.B, l.MB, l.C, l.MC, l.D, l.X};
    for (int k = 0; k < 8; ++k)
      if (bits(want[k]) != bits(got[k])) {
        ADD_FAILURE() << v.id << " quadric " << x << " sum " << k << ": lanes " << std::hexfloat << got[k]
                      << ", scalar " << want[k];
        return 0;
      }
  }
  return n;
}

std::vector<qv::Vector> generated() {
  std::vector<qv::Vector> out;
  for (const qv::Family& fam : qv::families()) {
    for (int per : {1, 7, 50}) {
      qv::GenOptions opt;
      opt.count = 60;
      opt.quads_per_vector = per;
      fam.generate(opt, [&](const qv::Vector& v) {
        if (qd::domain_of(v) == qo::Domain::kOk) out.push_back(v);
      });
      if (fam.name == qv::families()[0].name) break;  // the default set ignores the options
    }
  }
  return out;
}

// n quadrics (1..50) and a ray of random finite floats: exponents over the
// whole range, subnormals and zeros included.
qv::Vector random_bits(std::mt19937_64& rng) {
  auto word = [&] {
    for (;;) {
      const std::uint32_t u = static_cast<std::uint32_t>(rng());
      if ((u & 0x7F800000U) != 0x7F800000U) return std::bit_cast<float>(rng() % 8 == 0 ? u & 0x807FFFFFU : u);
    }
  };
  qv::Vector v;
  v.id = "bits";
  v.num_quads = static_cast<std::int32_t>(1 + rng() % 50);
  v.quads.resize(static_cast<std::size_t>(v.num_quads));
  for (auto& q : v.quads)
    for (auto& c : q) c = word();
  for (std::size_t k = 0; k < 3; ++k) v.ray.origin[k] = word(), v.ray.direction[k] = word();
  return v;
}

TEST_F(FilterInternal, LanesEqualScalarOnEveryTarget) {
  const std::vector<qv::Vector> vs = generated();
  ASSERT_GT(vs.size(), 500U);
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_GE(targets.size(), 2U) << "expected a SIMD target and the scalar fallback";
  for (const std::int64_t t : targets) {
    hwy::SetSupportedTargetsForTest(t);
    std::size_t lanes = 0;
    for (const auto& v : vs) lanes += check(v);
    std::mt19937_64 rng(static_cast<std::uint64_t>(t));
    for (int k = 0; k < 3000; ++k) lanes += check(random_bits(rng));
    EXPECT_GT(lanes, 50000U) << hwy::TargetName(t);
    if (HasFailure()) FAIL() << "target " << hwy::TargetName(t);
  }
}

// Compress keeps an expansion's value exactly (subtracting the compressed
// components from the raw expansion leaves exactly zero), keeps its sign,
// leaves nonzero components of strictly increasing magnitude, and never adds
// components: on A, B and C of generated scenes and random bit patterns, in
// double and in binary128.
template <typename E>
void compress_check(const qv::Vector& v, std::size_t* before, std::size_t* after, int* worst) {
  using T = typename E::Value;
  for (std::size_t x = 0; x < static_cast<std::size_t>(v.num_quads); ++x) {
    const qd::TermsOf<E> t(v.quads[x].data(), v.ray);
    E raw[3];
    t.A(raw[0]), t.B(raw[1]), t.C(raw[2]);
    for (const E& r : raw) {
      E c;
      c.assign(r);
      c.compress();
      ASSERT_LE(c.m, r.m);
      ASSERT_EQ(c.sign(), r.sign());
      for (int k = 0; k < c.m; ++k) {
        ASSERT_NE(c.c[k], T(0));
        if (k + 1 < c.m) {
          ASSERT_LT(c.c[k] < 0 ? -c.c[k] : c.c[k], c.c[k + 1] < 0 ? -c.c[k + 1] : c.c[k + 1]);
        }
      }
      E diff;
      diff.assign(r);
      for (int k = 0; k < c.m; ++k) diff.add(-c.c[k]);
      ASSERT_EQ(diff.m, 0) << "compress changed the value";
      *before += static_cast<std::size_t>(r.m), *after += static_cast<std::size_t>(c.m);
      *worst = std::max(*worst, c.m);
    }
  }
}

TEST_F(FilterInternal, ExpansionCompressKeepsTheValue) {
  std::vector<qv::Vector> vs = generated();
  std::mt19937_64 rng(5);
  for (int k = 0; k < 3000; ++k) vs.push_back(random_bits(rng));
  std::size_t before = 0, after = 0, before_q = 0, after_q = 0;
  int worst = 0, worst_q = 0;
  for (const auto& v : vs) {
    compress_check<qd::ExpansionD>(v, &before, &after, &worst);
    compress_check<qd::Expansion>(v, &before_q, &after_q, &worst_q);
    if (HasFailure()) FAIL() << "vector " << v.id;
  }
  std::printf("compress: double %zu -> %zu components (at most %d after), binary128 %zu -> %zu (at most %d)\n",
              before, after, worst, before_q, after_q, worst_q);
  EXPECT_LT(after, before);
  EXPECT_LT(after_q, before_q);
}

// The exact A, B, C and disc as double expansions (coeff_expansions: disc a
// row at a time, compressed between rows) equal exact_quad's GMP values
// exactly, on generated scenes and random bit patterns; among them discs
// whose terms would not all have fit the storage at once (the
// row-by-row compression is what let them through).
TEST_F(FilterInternal, CoeffExpansionsEqualGmp) {
  std::vector<qv::Vector> vs = generated();
  std::mt19937_64 rng(9);
  for (int k = 0; k < 3000; ++k) vs.push_back(random_bits(rng));
  auto value = [](const qd::ExpansionD& e) {
    qd::Dy sum = qd::dy_from_int(0);
    for (int k = 0; k < e.m; ++k) sum = sum + qd::dy_from_double(e.c[k]);
    return sum;
  };
  std::size_t fitted = 0, long_discs = 0, failed = 0;
  for (const auto& v : vs) {
    for (std::size_t x = 0; x < static_cast<std::size_t>(v.num_quads); ++x) {
      const float* q = v.quads[x].data();
      qd::ExpansionD A, B, C, D;
      if (!qd::coeff_expansions(q, v.ray, A, B, C, D)) {
        ++failed;
        continue;
      }
      ++fitted;
      if (2 * (B.m * B.m + A.m * C.m) > qd::ExpansionD::kCap) ++long_discs;
      const qd::ExactQuad e = qd::exact_quad(q, v.ray);
      ASSERT_EQ(qd::cmp(value(A), e.A), 0) << v.id << " quad " << x;
      ASSERT_EQ(qd::cmp(value(B), e.B), 0) << v.id << " quad " << x;
      ASSERT_EQ(qd::cmp(value(C), e.C), 0) << v.id << " quad " << x;
      ASSERT_EQ(qd::cmp(value(D), e.D), 0) << v.id << " quad " << x;
      ASSERT_EQ(D.sign(), qd::sign(e.D)) << v.id << " quad " << x;
    }
  }
  std::printf("coeff_expansions: %zu fitted (%zu discs of more terms than the storage), %zu did not\n", fitted,
              long_discs, failed);
  EXPECT_GT(fitted, 50000u);
  EXPECT_GT(long_discs, 100u);
}

// next_up and next_down are nextafter towards +inf and -inf on every
// encoding class: zeros, subnormals, the binade edges, the largest finite,
// infinities (NaN stays NaN), and random bit patterns.
TEST_F(FilterInternal, NextUpAndDownAreNextafter) {
  std::vector<std::uint64_t> us = {0, 1, 2, 0x000F'FFFF'FFFF'FFFFULL, 0x0010'0000'0000'0000ULL,
                                   0x3FF0'0000'0000'0000ULL, 0x3FEF'FFFF'FFFF'FFFFULL, 0x7FEF'FFFF'FFFF'FFFFULL,
                                   0x7FF0'0000'0000'0000ULL, 0x7FF8'0000'0000'0000ULL, 0x7FF0'0000'0000'0001ULL};
  for (std::size_t k = 0, m = us.size(); k < m; ++k) us.push_back(us[k] | 0x8000'0000'0000'0000ULL);
  std::mt19937_64 rng(11);
  for (int k = 0; k < 1000000; ++k) us.push_back(rng());
  for (const std::uint64_t u : us) {
    const double x = std::bit_cast<double>(u);
    const double up = qd::next_up(x), down = qd::next_down(x);
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(up) && std::isnan(down)) << std::hex << u;
      continue;
    }
    ASSERT_EQ(bits(up), bits(std::nextafter(x, INFINITY))) << std::hex << u;
    ASSERT_EQ(bits(down), bits(std::nextafter(x, -INFINITY))) << std::hex << u;
  }
}

// iv_div's two sign-chosen divisions against the least and greatest of the
// four endpoint quotients, on random intervals: every sign pattern, zero
// endpoints, exponents from subnormal to overflowing quotients.
TEST_F(FilterInternal, IntervalDivisionEqualsFourQuotients) {
  std::mt19937_64 rng(7);
  auto value = [&]() -> double {
    switch (rng() % 8) {
      case 0: return 0.0;
      case 1: return -0.0;
      case 2: return std::ldexp(static_cast<double>(rng() % 1000 + 1), static_cast<int>(rng() % 2100) - 1080);
      default: {
        const double m = static_cast<double>(rng() >> 11) * 0x1p-53 + 0.5;
        return (rng() & 1 ? -m : m) * std::ldexp(1.0, static_cast<int>(rng() % 200) - 100);
      }
    }
  };
  auto four = [](const qd::Iv& a, const qd::Iv& b) {
    const double p1 = a.lo / b.lo, p2 = a.lo / b.hi, p3 = a.hi / b.lo, p4 = a.hi / b.hi;
    return qd::Iv{qd::next_down(std::min(std::min(p1, p2), std::min(p3, p4))),
                  qd::next_up(std::max(std::max(p1, p2), std::max(p3, p4)))};
  };
  int checked = 0;
  for (int k = 0; k < 2000000; ++k) {
    double a0 = value(), a1 = value(), b0 = std::fabs(value()), b1 = std::fabs(value());
    if (a1 < a0) std::swap(a0, a1);
    if (b0 == 0 || b1 == 0) continue;  // b must not contain zero
    if (b1 < b0) std::swap(b0, b1);
    if (rng() & 1) std::swap(b0, b1), b0 = -b0, b1 = -b1;
    const qd::Iv a{a0, a1}, b{b0, b1};
    if (a0 == 0 && a1 == 0) continue;  // iv_div's exact zero
    if (!std::isfinite(a0) || !std::isfinite(a1) || !std::isfinite(b0) || !std::isfinite(b1)) {
      ASSERT_TRUE(std::isinf(qd::iv_div(a, b).lo) && std::isinf(qd::iv_div(a, b).hi));  // the whole line
      continue;
    }
    const qd::Iv got = qd::iv_div(a, b), want = four(a, b);
    ASSERT_EQ(bits(got.lo), bits(want.lo)) << std::hexfloat << a0 << " " << a1 << " / " << b0 << " " << b1;
    ASSERT_EQ(bits(got.hi), bits(want.hi)) << std::hexfloat << a0 << " " << a1 << " / " << b0 << " " << b1;
    ++checked;
  }
  EXPECT_GT(checked, 1000000);
}

}  // namespace
