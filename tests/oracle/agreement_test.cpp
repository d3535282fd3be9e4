// Property: the certified filter decides exactly as exact arithmetic does, on
// >= 1M generated vectors (typical scenes and adversarial ones: A near zero,
// disc near zero, roots near eps, huge exponent spans, subnormals, inf, NaN).
// Every decision, both references' words and the judge's class must agree;
// the class is never kUnexplained.
//
// QUADCHECK_SCALE (default 1) multiplies the vector count; QUADCHECK_SEED
// changes the seed. Runs on 2 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "support.hpp"

namespace quadcheck::oracle {
namespace {

using testing::f;
using testing::u;

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uni() { return static_cast<double>(next() >> 11) * 0x1p-53; }
  float range(double lo, double hi) { return static_cast<float>(lo + (hi - lo) * uni()); }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  bool chance(double p) { return uni() < p; }
  float any_bits() { return f(static_cast<std::uint32_t>(next())); }
  float finite_bits() {
    for (;;) {
      const float x = any_bits();
      if (std::isfinite(x)) return x;
    }
  }
  float subnormal() { return f((static_cast<std::uint32_t>(next()) & 0x807FFFFFu) | 1u); }
  float tiny() { return range(-1, 1) * std::ldexp(1.0F, -(10 + below(20))); }
};

using vectors::Coeffs;

// (x - c)^T diag(q) (x - c) + off-diagonal terms - k, in float.
Coeffs shape(Rng& r, std::array<float, 3> c, std::array<float, 3> q, float k, bool offdiag) {
  Coeffs s{};
  s[0] = q[0], s[4] = q[1], s[7] = q[2];
  if (offdiag) s[1] = r.range(-0.3, 0.3), s[2] = r.range(-0.3, 0.3), s[5] = r.range(-0.3, 0.3);
  s[3] = -q[0] * c[0], s[6] = -q[1] * c[1], s[8] = -q[2] * c[2];
  s[9] = q[0] * c[0] * c[0] + q[1] * c[1] * c[1] + q[2] * c[2] * c[2] - k;
  return s;
}

std::array<float, 3> point(Rng& r, double s) { return {r.range(-s, s), r.range(-s, s), r.range(-s, s)}; }

Coeffs typical_quadric(Rng& r, std::array<float, 3>* centre) {
  const auto c = point(r, 10);
  *centre = c;
  const float rad = r.range(0.2, 4);
  switch (r.below(7)) {
    case 0: return shape(r, c, {1, 1, 1}, rad * rad, false);                       // sphere
    case 1: return shape(r, c, {r.range(0.1, 3), r.range(0.1, 3), r.range(0.1, 3)}, rad, r.chance(0.5));  // ellipsoid
    case 2: return shape(r, c, {1, 1, 0}, rad * rad, false);                       // cylinder
    case 3: return shape(r, c, {1, 1, -1}, 0, false);                              // cone
    case 4: return shape(r, c, {1, 1, -1}, r.chance(0.5) ? rad : -rad, false);     // hyperboloids
    case 5: {                                                                      // plane (A == 0)
      Coeffs s{};
      s[3] = r.range(-1, 1), s[6] = r.range(-1, 1), s[8] = r.range(-1, 1), s[9] = r.range(-10, 10);
      return s;
    }
    default: {  // paraboloid x^2 + y^2 - z
      Coeffs s = shape(r, c, {1, 1, 0}, 0, false);
      s[8] = -0.5F;
      return s;
    }
  }
}

vectors::Vector generate(Rng& r) {
  vectors::Vector v;
  const int kind = r.below(10);
  const int n = 1 + r.below(kind == 0 ? 4 : 2);
  std::array<float, 3> centre{};
  for (int i = 0; i < n; ++i) v.quads.push_back(typical_quadric(r, &centre));
  v.ray.origin = point(r, 20);
  for (std::size_t k = 0; k < 3; ++k) v.ray.direction[k] = centre[k] - v.ray.origin[k] + r.range(-1, 1);
  auto& d = v.ray.direction;
  auto& o = v.ray.origin;
  switch (kind) {
    case 0: break;  // typical scene
    case 1: {       // random bit patterns (finite mostly)
      for (auto& w : o) w = r.chance(0.9) ? r.finite_bits() : r.any_bits();
      for (auto& w : d) w = r.chance(0.9) ? r.finite_bits() : r.any_bits();
      for (auto& q : v.quads)
        for (auto& w : q) w = r.chance(0.5) ? 0.0F : (r.chance(0.98) ? r.finite_bits() : r.any_bits());
      break;
    }
    case 2: {  // A near zero: a cone and a direction near its asymptotic cone
      const auto c = point(r, 5);
      v.quads[0] = shape(r, c, {1, 1, -1}, r.range(-1, 1), false);
      const double th = r.uni() * 6.283;
      d = {static_cast<float>(std::cos(th)), static_cast<float>(std::sin(th)), static_cast<float>(1 + r.tiny())};
      if (r.chance(0.5)) d[2] = std::nextafter(1.0F, r.chance(0.5) ? 2.0F : 0.0F);
      break;
    }
    case 3: {  // disc near zero: a ray grazing a sphere
      const auto c = point(r, 5);
      const float rad = r.range(0.5, 3);
      v.quads[0] = shape(r, c, {1, 1, 1}, rad * rad, false);
      d = {1, 0, 0};
      const float off = static_cast<float>(rad * (1 + r.tiny()));
      o = {c[0] - r.range(2, 20), c[1] + off, c[2]};
      if (r.chance(0.3)) o[1] = c[1] + rad;
      break;
    }
    case 4: {  // a root near eps: origin about eps before the surface
      const auto c = point(r, 5);
      const float rad = r.range(0.5, 3);
      v.quads[0] = shape(r, c, {1, 1, 1}, rad * rad, false);
      if (r.chance(0.3)) v.quads[0] = shape(r, c, {-1, -1, -1}, -rad * rad, false);
      d = {1, 0, 0};
      const double t = 0.0008 * (1 + r.tiny());
      o = {static_cast<float>(c[0] - rad - (r.chance(0.5) ? t : -t)), c[1], c[2]};
      if (r.chance(0.5)) o[0] = static_cast<float>(c[0] + rad - t);  // inside, far side near eps
      break;
    }
    case 5: {  // huge exponent spans
      for (auto& q : v.quads) {
        const int k = -140 + r.below(240);
        for (auto& w : q) w = std::ldexp(w, k);
      }
      const int m = -60 + r.below(120);
      for (auto& w : d) w = std::ldexp(w, m);
      if (r.chance(0.5)) {
        const int p = -60 + r.below(120);
        for (auto& w : o) w = std::ldexp(w, p);
      }
      break;
    }
    case 6: {  // subnormals
      for (auto& q : v.quads)
        for (auto& w : q)
          if (r.chance(0.3)) w = r.subnormal();
      for (auto& w : d)
        if (r.chance(0.3)) w = r.subnormal();
      for (auto& w : o)
        if (r.chance(0.3)) w = r.subnormal();
      break;
    }
    case 7: {  // duplicates, negations: ties and A < 0
      const Coeffs q = v.quads[0];
      Coeffs neg = q;
      for (auto& w : neg) w = -w;
      v.quads.push_back(r.chance(0.5) ? q : neg);
      if (r.chance(0.5)) v.quads.insert(v.quads.begin(), neg);
      break;
    }
    case 8: {  // non-finite sprinkle
      float* words[] = {&o[0], &d[1], &v.quads[0][static_cast<std::size_t>(r.below(10))]};
      const float specials[] = {INFINITY, -INFINITY, NAN, f(0x7F800001u)};
      *words[r.below(3)] = specials[r.below(4)];
      break;
    }
    default: {  // near-cap hits and axis-aligned exact geometry
      if (r.chance(0.5)) {
        Coeffs s{};
        s[0] = 1;
        s[9] = -f(u(1.0e12F) + static_cast<std::uint32_t>(r.below(64)) - 32u);
        v.quads[0] = s;
        o = {0, 0, 0};
        d = {1, 0, 0};
      } else {
        for (auto& w : o) w = std::round(w);
        d = {1, 0, 0};
      }
      break;
    }
  }
  v.num_quads = static_cast<std::int32_t>(v.quads.size());
  return v;
}

bool same_ref(const Reference& a, const Reference& b) {
  if (a.defined != b.defined || a.index != b.index || a.candidate != b.candidate ||
      a.normal_defined != b.normal_defined)
    return false;
  for (std::size_t k = 0; k < 8; ++k)
    if (u(a.words[k]) != u(b.words[k])) return false;
  return true;
}

bool same_quad(const QuadInfo& a, const QuadInfo& b) {
  return a.sign_a == b.sign_a && a.sign_disc == b.sign_disc && a.smaller_vs_eps == b.smaller_vs_eps &&
         a.larger_vs_eps == b.larger_vs_eps && a.sign_b == b.sign_b && a.sign_c == b.sign_c &&
         a.linear_vs_eps == b.linear_vs_eps && a.exact_branch == b.exact_branch &&
         a.kernel_candidate == b.kernel_candidate && a.truth_candidate == b.truth_candidate &&
         a.geometry == b.geometry && a.ray_in_surface == b.ray_in_surface;
}

void dump(const vectors::Vector& v, const char* what) {
  std::fprintf(stderr, "MISMATCH (%s): ray", what);
  for (float w : v.ray.origin) std::fprintf(stderr, " %08x", u(w));
  for (float w : v.ray.direction) std::fprintf(stderr, " %08x", u(w));
  for (const auto& q : v.quads) {
    std::fprintf(stderr, " | q");
    for (float w : q) std::fprintf(stderr, " %08x", u(w));
  }
  std::fprintf(stderr, "\n");
}

TEST(Agreement, FilterMatchesExactOnAMillionVectors) {
  const char* scale_env = std::getenv("QUADCHECK_SCALE");
  const double scale = scale_env ? std::atof(scale_env) : 1.0;
  const char* seed_env = std::getenv("QUADCHECK_SEED");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 0) : 20240611u;
  const std::uint64_t total = static_cast<std::uint64_t>(1'000'000 * scale);
  constexpr int kThreads = 2;
  std::atomic<std::uint64_t> mismatches{0}, unexplained{0}, judged{0}, fast_quads{0}, exact_quads{0};
  std::array<std::atomic<std::uint64_t>, kClassCount> class_counts{};
  std::mutex print;
  reset_counters();
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&](int tid) {
    Rng r{seed * 0x100000001B3ull + static_cast<std::uint64_t>(tid)};
    Options fast, exact;
    exact.force_exact = true;
    for (std::uint64_t i = static_cast<std::uint64_t>(tid); i < total; i += kThreads) {
      const vectors::Vector v = generate(r);
      const Analysis a = analyze(v, fast);
      const Analysis b = analyze(v, exact);
      bool ok = a.domain == b.domain && same_ref(a.exact_kernel, b.exact_kernel) &&
                same_ref(a.geometric, b.geometric) && a.quads.size() == b.quads.size();
      for (std::size_t x = 0; ok && x < a.quads.size(); ++x) ok = same_quad(a.quads[x], b.quads[x]);
      for (const auto& q : a.quads) (q.exact_path ? exact_quads : fast_quads).fetch_add(1);
      if (!ok && mismatches.fetch_add(1) < 10) {
        std::lock_guard<std::mutex> g(print);
        dump(v, "filter vs exact");
      }
      // The judge on the core model's words: every 8th vector.
      if (i % 8 == 0) {
        const Judgement j = judge(v, testing::model_result(v), fast);
        judged.fetch_add(1);
        class_counts[static_cast<std::size_t>(j.cls)].fetch_add(1);
        if (j.cls == Class::kUnexplained && unexplained.fetch_add(1) < 10) {
          std::lock_guard<std::mutex> g(print);
          dump(v, j.explanation.c_str());
        }
      }
    }
  };
  std::vector<std::thread> th;
  for (int t = 0; t < kThreads; ++t) th.emplace_back(work, t);
  for (auto& t : th) t.join();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Counters c = counters();
  std::printf("vectors %llu in %.1f s (2 threads), judged %llu\n", static_cast<unsigned long long>(total), secs,
              static_cast<unsigned long long>(judged.load()));
  std::printf("counters (both runs): quads fast %llu exact %llu | compares fast %llu exact %llu | outputs fast %llu exact %llu "
              "| midpoints exact %llu\n",
              static_cast<unsigned long long>(c.quads_fast), static_cast<unsigned long long>(c.quads_exact),
              static_cast<unsigned long long>(c.compares_fast), static_cast<unsigned long long>(c.compares_exact),
              static_cast<unsigned long long>(c.outputs_fast), static_cast<unsigned long long>(c.outputs_exact),
              static_cast<unsigned long long>(c.midpoints_exact));
  for (std::size_t k = 0; k < kClassCount; ++k)
    if (class_counts[k].load() != 0)
      std::printf("  %-32s %llu\n", class_name(static_cast<Class>(k)),
                  static_cast<unsigned long long>(class_counts[k].load()));
  EXPECT_EQ(mismatches.load(), 0u);
  EXPECT_EQ(unexplained.load(), 0u);
  std::printf("default path: quadrics decided by the filter %llu, by exact arithmetic %llu (%.3f%%)\n",
              static_cast<unsigned long long>(fast_quads.load()), static_cast<unsigned long long>(exact_quads.load()),
              100.0 * static_cast<double>(exact_quads.load()) /
                  static_cast<double>(fast_quads.load() + exact_quads.load() + 1));
  // The filter's strength: since the double expansions compress between
  // disc's rows (fast.hpp disc_expansion), no quadric of these vectors has
  // needed GMP for its decisions (4,563 of 1.6 M, 0.285%, did before); at most one in 10^4
  // may. The exact decisions themselves are the force_exact runs above.
  EXPECT_LE(exact_quads.load() * 10000, fast_quads.load() + exact_quads.load());
  EXPECT_GT(fast_quads.load(), 0u);
  std::printf("binary128 tier: quads %llu, references %llu\n", static_cast<unsigned long long>(c.quads_tight),
              static_cast<unsigned long long>(c.outputs_tight));
  EXPECT_GT(c.quads_tight, 0u);
  EXPECT_GT(c.outputs_tight, 0u);
}

// The binary128 tier (fast.hpp, tight_coeffs) on the vectors it exists for:
// rays grazing a quadric, so that disc is 2^-12 .. 2^-46 of B^2 and stage
// 1's double bound (28u (M_B^2 + 4 M_A M_C)) leaves the disc's sign, the
// roots' eps tests or the words open. Every decision and word of both
// references, and the judge's class, must equal force_exact's; the tier must
// decide most of them (the exact fallback is what is left). Boundary
// vectors ride along: the exactly tangent ray (disc == 0 exactly, a double
// root: the tier's exact expansions must decide it, never GMP), and planes
// (A == 0) crossed at a grazing angle, B a few 2^-66 of M_B or exactly 0, so
// that the linear root -C/B comes from B's tier enclosure.
TEST(Agreement, Binary128TierMatchesExactOnGrazingRays) {
  Rng r{0x5EEDu};
  Options fast, exact;
  exact.force_exact = true;
  reset_counters();
  std::uint64_t mismatches = 0, vectors_made = 0, tangent = 0;
  std::uint64_t fast_quads = 0, fast_exact_quads = 0, tangent_exact_quads = 0;  // the default (filtered) runs
  for (int i = 0; i < 20000; ++i) {
    vectors::Vector v;
    const auto c = point(r, 5);
    const float rad = r.range(0.5, 3);
    const int kind = r.below(5);
    Coeffs q = shape(r, c, {1, 1, 1}, rad * rad, false);  // sphere
    if (kind == 1) q = shape(r, c, {r.range(0.5, 2), r.range(0.5, 2), r.range(0.5, 2)}, rad, true);  // ellipsoid
    if (kind == 2)
      for (auto& w : q) w = -w;  // A < 0
    v.quads.push_back(q);
    std::array<float, 3> other{};
    if (r.chance(0.5)) v.quads.push_back(typical_quadric(r, &other));
    // A ray along x at height c_y + rad (1 - 2^-k): disc ~ 2^-k of B^2.
    const int k = 12 + r.below(35);
    const double h = rad * (1 - (r.chance(0.5) ? 1 : -1) * std::ldexp(1.0, -k));
    v.ray.direction = {1, static_cast<float>(r.tiny() * 1e-3), 0};
    // From far away (2^4 .. 2^24), so that disc is also tiny beside M_B^2.
    v.ray.origin = {static_cast<float>(c[0] - std::ldexp(r.range(1, 2), 4 + r.below(21))), static_cast<float>(c[1] + h),
                    c[2]};
    if (kind == 3) {
      // Exactly tangent (disc == 0 exactly): unit sphere at 0, y = 1, along x.
      q = vectors::Coeffs{1, 0, 0, 0, 1, 0, 0, 1, 0, -1};
      v.quads[0] = q;
      v.ray.origin = {-r.range(2, 20), 1.0F, 0.0F};
      v.ray.direction = {1, 0, 0};
      ++tangent;
    }
    if (kind == 4) {
      // A plane 2d x + 2g y + 2i z + j = 0 with d = 1 + 2^-23, g = -1,
      // i = 2^-23, and a direction with dx = 1 - 2^-23, dy = 1,
      // dz = 2^-23 (1 + m 2^-20): B = 2 (d dx + g dy + i dz) = m 2^-65, m in -8..8.
      const float e23 = std::ldexp(1.0F, -23);
      q = vectors::Coeffs{0, 0, 0, 1 + e23, 0, 0, -1, 0, e23, static_cast<float>(r.range(-4, 4))};
      v.quads[0] = q;
      const int m = static_cast<int>(r.below(17)) - 8;
      v.ray.direction = {1 - e23, 1, e23 * (1 + static_cast<float>(m) * std::ldexp(1.0F, -20))};
      v.ray.origin = {static_cast<float>(r.range(-2, 2)), static_cast<float>(r.range(-2, 2)), 0.0F};
    }
    v.num_quads = static_cast<std::int32_t>(v.quads.size());
    ++vectors_made;
    const std::uint64_t before = counters().quads_exact;
    const Analysis a = analyze(v, fast);
    fast_exact_quads += counters().quads_exact - before;
    fast_quads += a.quads.size();
    if (kind == 3) tangent_exact_quads += counters().quads_exact - before;
    const Analysis b = analyze(v, exact);
    bool ok = a.domain == b.domain && same_ref(a.exact_kernel, b.exact_kernel) &&
              same_ref(a.geometric, b.geometric) && a.quads.size() == b.quads.size();
    for (std::size_t x = 0; ok && x < a.quads.size(); ++x) ok = same_quad(a.quads[x], b.quads[x]);
    if (i % 4 == 0) {
      const vectors::Result res = testing::model_result(v);
      const Judgement jf = judge(v, res, fast), je = judge(v, res, exact);
      ok = ok && jf.cls == je.cls && jf.cls != Class::kUnexplained && jf.hit_errors.same_hit == je.hit_errors.same_hit &&
           jf.hit_errors.t.within == je.hit_errors.t.within;
    }
    if (!ok && mismatches++ < 10) dump(v, "binary128 tier vs exact");
  }
  // 50-quadric camera scenes: grazing quadrics whose normal cancels (the
  // gradient ~1e-4 against a point ~5), where stage 1's root is too wide for
  // the words.
  const vectors::Family* fam = vectors::find_family("mixed");
  ASSERT_NE(fam, nullptr);
  vectors::GenOptions go;
  go.rays = "camera";
  go.quads_per_vector = 50;
  go.count = 300;
  fam->generate(go, [&](const vectors::Vector& v) {
    ++vectors_made;
    const Analysis a = analyze(v, fast);
    const Analysis b = analyze(v, exact);
    bool ok = a.domain == b.domain && same_ref(a.exact_kernel, b.exact_kernel) &&
              same_ref(a.geometric, b.geometric) && a.quads.size() == b.quads.size();
    for (std::size_t x = 0; ok && x < a.quads.size(); ++x) ok = same_quad(a.quads[x], b.quads[x]);
    if (!ok && mismatches++ < 10) dump(v, "binary128 tier vs exact (mixed scene)");
  });
  const Counters cn = counters();
  std::printf("grazing: %llu vectors (%llu exactly tangent); binary128 tier: quads %llu, references %llu, hits %llu; "
              "exact: quads %llu, references %llu, hits %llu\n",
              static_cast<unsigned long long>(vectors_made), static_cast<unsigned long long>(tangent),
              static_cast<unsigned long long>(cn.quads_tight), static_cast<unsigned long long>(cn.outputs_tight),
              static_cast<unsigned long long>(cn.hits_tight), static_cast<unsigned long long>(cn.quads_exact),
              static_cast<unsigned long long>(cn.outputs_exact), static_cast<unsigned long long>(cn.hits_exact));
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(cn.quads_tight, 1000u);  // the tier decides (disc sign, eps tests) ...
  EXPECT_GT(cn.outputs_tight, 20u);  // ... and words
  EXPECT_GT(cn.hits_tight, 20u);
  // The exactly tangent rays (disc exactly 0, short operands) are decided in
  // binary128 exactly (fast.hpp, exact_coeffs_q), not by GMP; on the grazing
  // rays the exact fallback is what is left.
  std::printf("default runs: %llu quadrics, %llu by exact arithmetic (%llu in the tangent vectors)\n",
              static_cast<unsigned long long>(fast_quads), static_cast<unsigned long long>(fast_exact_quads),
              static_cast<unsigned long long>(tangent_exact_quads));
  EXPECT_EQ(tangent_exact_quads, 0u);
  EXPECT_LT(fast_exact_quads * 20, fast_quads);
}

// Stage 1 runs on SIMD lanes, one quadric per lane (oracle/src/stage1_simd.cpp),
// and a certainly negative disc is decided from the signs alone: every
// quadric count 1..50 (so every lane position, a part-filled last vector
// and its zero padding), with quadrics of every kind in every position:
// typical surfaces, certain misses (a ray far from a sphere: the sign
// shortcut), grazing misses and hits (disc beside its bound: no shortcut),
// exactly tangent spheres, random bit patterns, and repeats of an earlier
// quadric word for word (equal candidates). The filter must equal
// force_exact on every decision and both references, and the bound must be
// defined; the shortcut must have fired and the grazing ones must have gone
// past it.
TEST(Agreement, EveryLanePositionMatchesExact) {
  Rng r{0x1A5E5u};
  Options fast, exact;
  exact.force_exact = true;
  std::uint64_t mismatches = 0, quads = 0, certain_misses = 0, grazing = 0, misses_fast = 0, repeats = 0;
  for (int n = 1; n <= 50; ++n)
    for (int rep = 0; rep < 12; ++rep) {
      vectors::Vector v;
      v.id = "lanes/" + std::to_string(n) + "/" + std::to_string(rep);
      v.ray.origin = point(r, 12);
      v.ray.direction = {r.range(-1, 1), r.range(-1, 1), r.range(-1, 1)};
      const core::Ray& ray = v.ray;
      for (int x = 0; x < n; ++x) {
        std::array<float, 3> c{};
        Coeffs q = typical_quadric(r, &c);
        switch (r.below(6)) {
          case 0: {  // a unit sphere 40 units off the ray's line: disc certainly negative
            const double d0 = ray.direction[0], d1 = ray.direction[1], d2 = ray.direction[2];
            // w = d x e_z (or d x e_x when d is near the z axis), scaled to length 40
            double w0 = d1, w1 = -d0, w2 = 0;
            if (std::hypot(w0, w1) < 0.1) w0 = 0, w1 = d2, w2 = -d1;
            const double len = std::sqrt(w0 * w0 + w1 * w1 + w2 * w2);
            if (len == 0) break;
            const std::array<float, 3> off = {static_cast<float>(ray.origin[0] + 40 * w0 / len),
                                              static_cast<float>(ray.origin[1] + 40 * w1 / len),
                                              static_cast<float>(ray.origin[2] + 40 * w2 / len)};
            q = shape(r, off, {1, 1, 1}, 1, false);
            ++certain_misses;
            break;
          }
          case 1: {  // a sphere through which the ray just grazes: disc ~ 2^-k of B^2
            const int k = 10 + r.below(40);
            const float rad = r.range(0.5, 3);
            const std::array<float, 3> o = ray.origin;
            // centre on the normal of the direction, at distance rad (1 +- 2^-k)
            const double dn = std::hypot(ray.direction[0], ray.direction[1]);
            if (dn == 0) break;
            const double h = rad * (1 + (r.chance(0.5) ? 1 : -1) * std::ldexp(1.0, -k));
            const double t = r.range(2, 20);
            const std::array<float, 3> cen = {
                static_cast<float>(o[0] + t * ray.direction[0] - h * ray.direction[1] / dn),
                static_cast<float>(o[1] + t * ray.direction[1] + h * ray.direction[0] / dn),
                static_cast<float>(o[2] + t * ray.direction[2])};
            q = shape(r, cen, {1, 1, 1}, rad * rad, false);
            ++grazing;
            break;
          }
          case 2:
            for (auto& w : q) w = r.finite_bits();
            break;
          case 3:  // a repeat of an earlier quadric, word for word (analyze takes the first one's decisions)
            if (x > 0) q = v.quads[static_cast<std::size_t>(r.below(x))], ++repeats;
            break;
          default:
            break;
        }
        v.quads.push_back(q);
      }
      v.num_quads = n;
      quads += static_cast<std::uint64_t>(n);
      const Analysis a = analyze(v, fast);
      const Analysis b = analyze(v, exact);
      bool ok = a.domain == b.domain && same_ref(a.exact_kernel, b.exact_kernel) &&
                same_ref(a.geometric, b.geometric) && a.quads.size() == b.quads.size();
      for (std::size_t x = 0; ok && x < a.quads.size(); ++x) ok = same_quad(a.quads[x], b.quads[x]);
      for (const QuadInfo& qi : a.quads) misses_fast += qi.sign_disc == Sign::kNeg && !qi.exact_path;
      if (a.domain == Domain::kOk) {
        core::Trace tr;
        core::evaluate(v.input(), core::Profile{}, &tr);
        ok = ok && bound(v, tr, core::Profile{}).defined;
        if (rep % 3 == 0) {
          const vectors::Result res = testing::model_result(v);
          const Judgement jf = judge(v, res, fast), je = judge(v, res, exact);
          ok = ok && jf.cls == je.cls && jf.cls != Class::kUnexplained;
        }
      }
      if (!ok && mismatches++ < 10) dump(v, "lanes vs exact");
    }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(quads, 50u * 51u / 2u * 12u);
  EXPECT_GT(certain_misses, 1000u);
  EXPECT_GE(misses_fast, certain_misses);  // the constructed misses (and more) decided by the filter
  EXPECT_GT(grazing, 1000u);
  EXPECT_GT(repeats, 1000u);
}

}  // namespace
}  // namespace quadcheck::oracle
