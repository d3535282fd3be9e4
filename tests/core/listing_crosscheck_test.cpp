// Cross-check of the core model against the paper's listing itself
// (hw/kernel/dma_master_test.cpp, built -O0 -ffp-contract=off as Vitis C
// simulation builds it):
//   quadcheck_listing_int32 (long read as int)  ==  core, profile "intended";
//   quadcheck_listing_lp64  (long is 64 bits)   ==  core, read=lp64 with an
//     even or an odd word beyond y (which one is recorded: the hit normal's
//     sign tells).
// ~100k seeded vectors: random spheres and general quadrics of mixed
// magnitudes, roots placed on the epsilon and the initial nearest t, ties,
// A == 0 by zeros, -0 and cancellation, overflowing gradients and points,
// subnormal scales, and special values injected from bit patterns. Every
// output word is compared by encoding; a mismatch prints the vector in hex.
// The core's Trace counts the branches and outcomes; each must be reached.
//
// QUADCHECK_CROSSCHECK_SEED and QUADCHECK_CROSSCHECK_N override the seed and
// the vector count.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "listing.hpp"
#include "support.hpp"

namespace {

using namespace qc_test;
using core::Branch;

using Buf = core::Buffer;

std::uint64_t env_u64(const char* name, std::uint64_t dflt) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 0) : dflt;
}

// The special values of core/float_bits.hpp.
const auto kSpecials = core::special_floats();

struct Gen {
  std::mt19937_64 rng;
  explicit Gen(std::uint64_t seed) : rng(seed) {}

  std::uint32_t u32() { return static_cast<std::uint32_t>(rng()); }
  int irange(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  float uni(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng); }
  float special() { return core::from_bits(kSpecials[static_cast<std::size_t>(irange(0, static_cast<int>(kSpecials.size()) - 1))].bits); }
  // sign * [1,2) * 2^e, e in [lo, hi]
  float mixed(int lo, int hi) {
    // one draw per statement: the order of draws is fixed whatever the compiler
    const float m = uni(1.0F, 2.0F);
    const float sign = chance(0.5) ? -1.0F : 1.0F;
    const int e = irange(lo, hi);
    return std::ldexp(m * sign, e);
  }
  float any_bits() { return core::from_bits(u32()); }
};

// Roots placed on t0 = T and t1 = T + 2h along x from the origin, as in
// kernel_branches_test.cpp (exact for T near 0.0008 and h = 2^-20; for other
// T and h merely close, which is as good a test).
void placed(float* q, float T, float h) {
  volatile float vt = T;
  const float u = vt + h;
  const float P = u * u;
  std::fill(q, q + 10, 0.0F);
  q[layout::kA] = 1.0F;
  q[layout::kD] = -u;
  q[layout::kJ] = P - h * h;
}

void sphere(float* q, const std::array<float, 3>& c, float r) {
  std::fill(q, q + 10, 0.0F);
  q[layout::kA] = q[layout::kE] = q[layout::kH] = 1.0F;
  q[layout::kD] = -c[0];
  q[layout::kG] = -c[1];
  q[layout::kI] = -c[2];
  q[layout::kJ] = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - r * r;
}

// One vector: the 514-word buffer and num_quads.
struct Vector {
  Buf buf{};
  std::int32_t n = 0;
  int kind = 0;
};

Vector make(Gen& g, std::uint64_t index) {
  Vector v;
  Buf& b = v.buf;
  // output region: random bit patterns, often NaNs and -0
  for (std::size_t k = 0; k < 8; ++k) b[k] = g.chance(0.3) ? g.special() : g.any_bits();
  // unused coefficient words: garbage the kernel copies but must not use
  for (std::size_t k = layout::kQuadBase; k < layout::kBufferWords; ++k)
    b[k] = g.chance(0.5) ? g.any_bits() : g.special();
  float* o = &b[layout::kRayOrigin];
  float* d = &b[layout::kRayDirection];
  const int r = g.irange(0, 99);
  int n = g.chance(0.1) ? g.irange(10, 50) : g.irange(1, 6);
  auto q = [&](int x) { return &b[layout::quad_word(static_cast<std::size_t>(x), 0)]; };

  if (r < 25) {  // spheres, scaled by 2^s, the ray aimed near one of them
    v.kind = 0;
    const int s = g.chance(0.3) ? g.irange(-40, 40) : g.irange(-3, 3);
    const float sc = std::ldexp(1.0F, s);
    std::array<float, 3> target{};
    for (int x = 0; x < n; ++x) {
      std::array<float, 3> c{g.uni(-10, 10) * sc, g.uni(-10, 10) * sc, g.uni(-10, 10) * sc};
      const float radius = g.uni(0.1F, 5.0F) * sc;
      sphere(q(x), c, radius);
      if (g.chance(0.6)) {  // an ellipsoid: small cross terms keep it positive definite
        q(x)[layout::kB] = g.uni(-0.4F, 0.4F);
        q(x)[layout::kC] = g.uni(-0.4F, 0.4F);
        q(x)[layout::kF] = g.uni(-0.4F, 0.4F);
      }
      if (g.chance(0.3)) {  // the same surface, every coefficient scaled by 2^k * m
        const float m = g.mixed(-30, 30);
        for (int k = 0; k < 10; ++k) q(x)[k] *= m;
      }
      if (x == 0) target = c;
    }
    for (int k = 0; k < 3; ++k) o[k] = g.uni(-20, 20) * sc;
    if (g.chance(0.2)) for (int k = 0; k < 3; ++k) o[k] = target[k];  // inside: far root
    const float dsc = g.chance(0.2) ? std::ldexp(1.0F, g.irange(-20, 20)) : 1.0F;
    const float away = g.chance(0.15) ? -1.0F : 1.0F;  // aimed away: behind
    for (int k = 0; k < 3; ++k) d[k] = away * dsc * (target[k] - o[k] + g.uni(-2, 2) * sc);
  } else if (r < 45) {  // general quadrics, mixed magnitudes, some zeros
    v.kind = 1;
    const int lo = g.chance(0.3) ? -60 : -6, hi = g.chance(0.3) ? 60 : 6;
    for (int x = 0; x < n; ++x)
      for (int k = 0; k < 10; ++k) q(x)[k] = g.chance(0.2) ? 0.0F : g.mixed(lo, hi);
    for (int k = 0; k < 3; ++k) {
      o[k] = g.chance(0.2) ? 0.0F : g.mixed(-4, 4);
      d[k] = g.chance(0.2) ? 0.0F : g.mixed(-4, 4);
    }
  } else if (r < 65) {  // roots placed: epsilon, initial nearest t, ties
    v.kind = 2;
    for (int k = 0; k < 3; ++k) o[k] = d[k] = 0.0F;
    d[0] = 1.0F;
    for (int x = 0; x < n; ++x) {
      const int w = g.irange(0, 5);
      if (w <= 2) {  // around 0.0008, exact placement (t0 or t1 on the boundary)
        const std::uint32_t T = 0x3A51B717u + static_cast<std::uint32_t>(g.irange(-3, 3));
        const std::uint32_t off = g.chance(0.5) ? 0u : 0x8000u;  // t1 = T when shifted down
        placed(q(x), core::from_bits(T - off), 0x1p-20F);
      } else if (w == 3) {  // around float(1000000.1), tangent
        const float R = core::from_bits(0x49742402u + static_cast<std::uint32_t>(g.irange(-2, 2)));
        volatile float vr = R;
        std::fill(q(x), q(x) + 10, 0.0F);
        q(x)[layout::kA] = 1.0F;
        q(x)[layout::kD] = -R;
        q(x)[layout::kJ] = vr * vr;
      } else if (w == 4 && x > 0) {  // a tie with the previous quadric
        std::copy(q(x - 1), q(x - 1) + 10, q(x));
      } else {  // roots anywhere, approximately placed
        const float T = g.mixed(-12, 12);
        const float h = g.mixed(-12, 4);
        placed(q(x), T, h);
      }
      q(x)[layout::kG] = g.chance(0.5) ? g.mixed(-3, 3) : 0.0F;
      q(x)[layout::kI] = g.chance(0.5) ? g.mixed(-3, 3) : 0.0F;
      if (g.chance(0.1)) q(x)[layout::kG] = 0x1p100F;  // gradient overflow: inf norm2
    }
  } else if (r < 75) {  // A == 0: planes, -0, cancellation, zero direction
    v.kind = 3;
    for (int k = 0; k < 3; ++k) {
      o[k] = g.mixed(-3, 3);
      d[k] = g.mixed(-3, 3);
    }
    for (int x = 0; x < n; ++x) {
      float* c = q(x);
      for (int k = 0; k < 10; ++k) c[k] = g.mixed(-3, 3);
      switch (g.irange(0, 3)) {
        case 0:  // a plane: no quadratic terms
          for (auto k : {layout::kA, layout::kB, layout::kC, layout::kE, layout::kF, layout::kH})
            c[k] = g.chance(0.5) ? 0.0F : -0.0F;
          break;
        case 1:  // x^2 - y^2 with the ray along (1, 1, 0)
          for (auto k : {layout::kB, layout::kC, layout::kF, layout::kH}) c[k] = 0.0F;
          c[layout::kA] = 1.0F;
          c[layout::kE] = -1.0F;
          d[0] = d[1] = 1.0F;
          d[2] = 0.0F;
          break;
        case 2:  // zero direction
          d[0] = d[1] = d[2] = g.chance(0.5) ? 0.0F : -0.0F;
          break;
        default:
          break;  // a general one next to them
      }
    }
  } else if (r < 82) {  // subnormal scales and a subnormal discriminant
    v.kind = 4;
    for (int k = 0; k < 3; ++k) o[k] = d[k] = 0.0F;
    d[0] = 1.0F;
    for (int x = 0; x < n; ++x) {
      float* c = q(x);
      std::fill(c, c + 10, 0.0F);
      if (g.chance(0.5)) {  // kernel_branches_test's subnormal discriminant, perturbed
        c[layout::kA] = 0x1p-62F;
        c[layout::kD] = -0x1p-61F;
        c[layout::kJ] = core::from_bits(core::bits(0x1.ff8p-61F) + static_cast<std::uint32_t>(g.irange(-4, 4)));
      } else {  // tiny coefficients
        for (int k = 0; k < 10; ++k) c[k] = g.chance(0.3) ? 0.0F : g.mixed(-150, -110);
        c[layout::kA] = g.mixed(-150, -120);
      }
      c[layout::kG] = g.chance(0.5) ? 1.0F : 0.0F;
    }
  } else if (r < 87) {  // an overflowing hit point: cylinder, huge dx
    v.kind = 5;
    o[0] = 0.0F;
    o[1] = -0.5F;
    o[2] = 0.0F;
    d[0] = std::ldexp(1.0F, g.irange(124, 127));
    d[1] = 1.0F;
    d[2] = 0.0F;
    for (int x = 0; x < n; ++x) {
      float* c = q(x);
      std::fill(c, c + 10, 0.0F);
      c[layout::kE] = c[layout::kH] = 1.0F;
      c[layout::kJ] = -g.uni(1.0F, 16.0F);  // radius 1..4: t1 up to 4.5, t1*dx may overflow
    }
  } else if (r < 97) {  // special values injected into a sphere scene
    v.kind = 6;
    for (int x = 0; x < n; ++x) {
      const std::array<float, 3> c{g.uni(-5, 5), g.uni(-5, 5), g.uni(-5, 5)};  // braces: in order
      const float radius = g.uni(0.5F, 3.0F);
      sphere(q(x), c, radius);
    }
    for (int k = 0; k < 3; ++k) {
      o[k] = g.uni(-10, 10);
      d[k] = -o[k] + g.uni(-1, 1);
    }
    const int hits = g.irange(1, 3);
    for (int h = 0; h < hits; ++h) {
      const int w = g.irange(0, 10 * n + 5);
      if (w < 6) b[layout::kRayOrigin + static_cast<std::size_t>(w)] = g.special();
      else q(0)[w - 6] = g.special();
    }
  } else {  // all bit patterns
    v.kind = 7;
    for (std::size_t k = layout::kRayOrigin; k < layout::kBufferWords; ++k) b[k] = g.any_bits();
  }
  if (index % 97 == 0) n = 0;
  if (index % 101 == 0) n = -g.irange(1, 5);
  v.n = n;
  return v;
}

std::string dump(const Vector& v) {
  std::string s = "num_quads = " + std::to_string(v.n) + ", kind " + std::to_string(v.kind) +
                  "\n  buffer words (hex):";
  const std::size_t used = layout::kQuadBase + static_cast<std::size_t>(std::max(v.n, 0)) * 10;
  for (std::size_t k = 0; k < used; ++k) {
    char w[16];
    std::snprintf(w, sizeof w, "%s%08x", k % 8 == 0 ? "\n   " : " ", core::bits(v.buf[k]));
    s += w;
  }
  return s;
}

core::Words8 run_listing(void (*fn)(volatile float*, int), const Vector& v) {
  Buf work = v.buf;  // the kernel writes words 0-7
  fn(work.data(), v.n);
  core::Words8 w{};
  std::copy(work.begin(), work.begin() + 8, w.begin());
  return w;
}

bool same(const core::Words8& a, const core::Words8& b) {
  for (std::size_t k = 0; k < 8; ++k)
    if (core::bits(a[k]) != core::bits(b[k])) return false;
  return true;
}

std::string words_diff(const core::Words8& listing, const core::Words8& model) {
  std::string s;
  for (std::size_t k = 0; k < 8; ++k)
    s += "\n  word " + std::to_string(k) + ": listing " + hexf(listing[k]) + "  model " +
         hexf(model[k]) + (core::bits(listing[k]) == core::bits(model[k]) ? "" : "  <--");
  return s;
}

TEST(CoreListing, RandomAndStructuredVectorsMatchTheListing) {
  const std::uint64_t seed = env_u64("QUADCHECK_CROSSCHECK_SEED", 0x9E3779B97F4A7C15ull);
  const std::uint64_t count = env_u64("QUADCHECK_CROSSCHECK_N", 100000);
  Gen g(seed);
  const core::Profile intended = spec("intended");
  core::Profile even = spec("read=lp64,beyond=0");
  core::Profile odd = spec("read=lp64,beyond=1");

  std::array<std::uint64_t, core::kBranchCount> branch{};
  std::uint64_t hits = 0, misses = 0, negative = 0, nan_out = 0, inf_out = 0, index_gt0 = 0,
                eps_boundary = 0, near_initial = 0, ftz_differs = 0;
  std::uint64_t lp64_even_only = 0, lp64_odd_only = 0, lp64_both = 0;
  int failures = 0;

  for (std::uint64_t it = 0; it < count && failures < 5; ++it) {
    const Vector v = make(g, it);
    const core::KernelInput in = core::input_from_buffer(v.buf, v.n);

    core::Trace tr;
    const auto traced = core::evaluate(in, intended, &tr);
    const auto model = core::evaluate(in, intended);
    const auto l32 = run_listing(&quadcheck_listing_int32, v);
    if (!same(l32, model.words) || !same(l32, traced.words)) {
      ++failures;
      ADD_FAILURE() << "int32 listing != core(intended), seed " << std::hex << seed << std::dec
                    << " vector " << it << "\n" << dump(v) << words_diff(l32, model.words)
                    << (same(model.words, traced.words) ? "" : "\n  (traced model differs too)");
    }

    const auto l64 = run_listing(&quadcheck_listing_lp64, v);
    const auto me = core::evaluate(in, even);
    const auto mo = core::evaluate(in, odd);
    const bool e = same(l64, me.words), o = same(l64, mo.words);
    if (e && o) ++lp64_both;
    else if (e) ++lp64_even_only;
    else if (o) ++lp64_odd_only;
    else {
      ++failures;
      ADD_FAILURE() << "lp64 listing matches neither beyond parity, vector " << it << "\n"
                    << dump(v) << "\n even:" << words_diff(l64, me.words) << "\n odd:"
                    << words_diff(l64, mo.words);
    }

    // coverage
    for (std::int32_t x = 0; x < tr.evaluated; ++x) {
      const auto& qt = tr.quads[static_cast<std::size_t>(x)];
      ++branch[static_cast<std::size_t>(qt.branch)];
      const std::uint32_t t0 = core::bits(qt.t0), t1 = core::bits(qt.t1);
      if ((qt.branch != Branch::kAZero && qt.branch != Branch::kDiscNegative) &&
          ((t0 >= 0x3A51B716u && t0 <= 0x3A51B719u) || (t1 >= 0x3A51B716u && t1 <= 0x3A51B719u)))
        ++eps_boundary;
      const std::uint32_t tf = core::bits(qt.t_final);
      if (tf >= 0x49742400u && tf <= 0x49742404u) ++near_initial;
    }
    if (v.n < 0) ++negative;
    if (model.hit()) {
      ++hits;
      if (tr.index > 0) ++index_gt0;
      for (std::size_t k = 1; k < 7; ++k) {
        if (core::is_nan(model.words[k])) ++nan_out;
        if (std::isinf(model.words[k])) ++inf_out;
      }
    } else {
      ++misses;
    }
    if (!same(core::evaluate(in, spec("sub=ftz")).words, model.words)) ++ftz_differs;
  }

  std::printf(
      "[crosscheck] seed 0x%llx, %llu vectors\n"
      "  branches: a_zero %llu, disc_negative %llu, behind %llu, near_root %llu, far_root %llu\n"
      "  hits %llu (index > 0: %llu), misses %llu, negative num_quads %llu\n"
      "  NaN normal/point words %llu, infinite words %llu, t0/t1 on 0x3A51B716..19 %llu,\n"
      "  candidates at float(1000000.1) +-4 ulp %llu, ftz changes the output %llu\n"
      "  lp64 listing: matches even beyond only %llu, odd only %llu, both (sign-blind) %llu\n",
      static_cast<unsigned long long>(seed), static_cast<unsigned long long>(count),
      static_cast<unsigned long long>(branch[0]), static_cast<unsigned long long>(branch[1]),
      static_cast<unsigned long long>(branch[2]), static_cast<unsigned long long>(branch[3]),
      static_cast<unsigned long long>(branch[4]), static_cast<unsigned long long>(hits),
      static_cast<unsigned long long>(index_gt0), static_cast<unsigned long long>(misses),
      static_cast<unsigned long long>(negative), static_cast<unsigned long long>(nan_out),
      static_cast<unsigned long long>(inf_out), static_cast<unsigned long long>(eps_boundary),
      static_cast<unsigned long long>(near_initial), static_cast<unsigned long long>(ftz_differs),
      static_cast<unsigned long long>(lp64_even_only), static_cast<unsigned long long>(lp64_odd_only),
      static_cast<unsigned long long>(lp64_both));

  // Every branch and every outcome class was exercised (scaled to the count).
  const std::uint64_t N = std::max<std::uint64_t>(1, count / 100);
  for (std::size_t k = 0; k < core::kBranchCount; ++k)
    EXPECT_GE(branch[k], N) << core::branch_name(static_cast<Branch>(k));
  EXPECT_GE(hits, N);
  EXPECT_GE(misses, N);
  EXPECT_GE(index_gt0, N / 10);
  EXPECT_GE(negative, N / 10);
  EXPECT_GE(nan_out, N / 10);
  EXPECT_GE(inf_out, N / 10);
  EXPECT_GE(eps_boundary, N);
  EXPECT_GE(near_initial, N / 10);
  EXPECT_GE(ftz_differs, N / 10);
  // The hit normals decide the parity on many vectors: the LP64 build must
  // have shown one parity (and only one: a mix would mean the word beyond y
  // changes between calls).
  EXPECT_GE(lp64_even_only + lp64_odd_only, N);
  EXPECT_TRUE(lp64_even_only == 0 || lp64_odd_only == 0)
      << "the word beyond y had both parities: even " << lp64_even_only << ", odd " << lp64_odd_only;
}

// calcInvSqRoot alone, on bit patterns of every exponent, both signs, NaNs.
TEST(CoreListing, InvSqrtMatchesTheListing) {
  using Ieee = core::Arith<core::Subnormals::kIeee, core::NanMode::kX86>;
  Gen g(0x1234567ull);
  std::uint64_t even_only = 0, odd_only = 0;
  int failures = 0;
  for (std::uint32_t k = 0; k < 200000 && failures < 5; ++k) {
    std::uint32_t u = k < kSpecials.size() ? kSpecials[k].bits : g.u32();
    if (k % 3 == 0) u &= 0x7FFFFFFFu;  // favour positive inputs, the kernel's norm2
    const float x = core::from_bits(u);
    const float l32 = quadcheck_listing_int32_invsqrt(x);
    const float m32 = core::inv_sqrt<Ieee>(x, core::InvSqrtRead::kInt32, 0);
    if (core::bits(l32) != core::bits(m32)) {
      ++failures;
      ADD_FAILURE() << "int32 calcInvSqRoot(" << hexu(u) << "): listing " << hexf(l32) << ", model "
                    << hexf(m32);
    }
    const float l64 = quadcheck_listing_lp64_invsqrt(x);
    const float me = core::inv_sqrt<Ieee>(x, core::InvSqrtRead::kLp64, 0);
    const float mo = core::inv_sqrt<Ieee>(x, core::InvSqrtRead::kLp64, 1);
    const bool e = core::bits(l64) == core::bits(me), o = core::bits(l64) == core::bits(mo);
    if (e && !o) ++even_only;
    if (o && !e) ++odd_only;
    if (!e && !o) {
      ++failures;
      ADD_FAILURE() << "lp64 calcInvSqRoot(" << hexu(u) << "): listing " << hexf(l64)
                    << ", model even " << hexf(me) << ", odd " << hexf(mo);
    }
  }
  std::printf("[crosscheck] calcInvSqRoot lp64: even beyond only %llu, odd only %llu\n",
              static_cast<unsigned long long>(even_only), static_cast<unsigned long long>(odd_only));
  EXPECT_GT(even_only + odd_only, 1000u);
}

}  // namespace
