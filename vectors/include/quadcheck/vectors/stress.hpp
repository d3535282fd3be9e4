// quadcheck vectors: stress families, the adversarial vectors of the soundness
// and tightness tests of oracle::bound(). Typical scenes and the adversarial cases of the issue:
// A near 0, disc near 0, roots near eps, cancellation in -B + sqrt(disc),
// huge exponent spans, subnormals, rays with components of mixed magnitudes,
// candidates near the cap, near-ties between quadrics, random bit patterns.
// Also the conditioning constructions (one quadric, one ray, one parameter:
// grazing angle, distance from the origin, closeness to a double root) that
// the stability sweeps (sweep/) and the conditioning tests of the bounds
// (tests/bounds/unit_test.cpp) share; see "Conditioning" below.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "quadcheck/core/profile.hpp"
#include "quadcheck/vectors/random.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors::stress {


enum class Family : int {
  kTypical,
  kANearZero,
  kDiscNearZero,
  kRootsNearEps,
  kCancellation,
  kExponentSpan,
  kSubnormal,
  kMixedRay,
  kNearCap,
  kNearTie,
  kRandomBits,
};
inline constexpr int kFamilyCount = 11;
// Families where no operand is extreme: the tightness target applies.
inline bool well_conditioned(Family f) { return f == Family::kTypical || f == Family::kNearTie; }

inline const char* family_name(Family f) {
  switch (f) {
    case Family::kTypical: return "typical";
    case Family::kANearZero: return "a_near_zero";
    case Family::kDiscNearZero: return "disc_near_zero";
    case Family::kRootsNearEps: return "roots_near_eps";
    case Family::kCancellation: return "cancellation";
    case Family::kExponentSpan: return "exponent_span";
    case Family::kSubnormal: return "subnormal";
    case Family::kMixedRay: return "mixed_ray";
    case Family::kNearCap: return "near_cap";
    case Family::kNearTie: return "near_tie";
    case Family::kRandomBits: return "random_bits";
  }
  return "?";
}

struct Gen {
  vectors::Rng r;
  explicit Gen(std::uint64_t seed) : r(seed) {}

  float uni(double lo, double hi) { return static_cast<float>(r.uniform(lo, hi)); }
  int below(int n) { return static_cast<int>(r.below(static_cast<std::uint64_t>(n))); }
  std::array<float, 3> pt(double s) { return {uni(-s, s), uni(-s, s), uni(-s, s)}; }
  float tiny(int lo, int hi) { return static_cast<float>(r.uniform(-1, 1) * std::ldexp(1.0, -(lo + below(hi - lo + 1)))); }
  float finite_bits() {
    for (;;) {
      const float x = std::bit_cast<float>(r.next_u32());
      if (std::isfinite(x)) return x;
    }
  }
  float subnormal() { return std::bit_cast<float>((r.next_u32() & 0x807FFFFFu) | 1u); }

  // sum_k q_k (x_k - c_k)^2 + optional cross terms - k
  Coeffs shape(std::array<float, 3> c, std::array<float, 3> q, float k, bool cross) {
    Coeffs s{};
    s[0] = q[0], s[4] = q[1], s[7] = q[2];
    if (cross) s[1] = uni(-0.3, 0.3), s[2] = uni(-0.3, 0.3), s[5] = uni(-0.3, 0.3);
    s[3] = -q[0] * c[0], s[6] = -q[1] * c[1], s[8] = -q[2] * c[2];
    s[9] = q[0] * c[0] * c[0] + q[1] * c[1] * c[1] + q[2] * c[2] * c[2] - k;
    return s;
  }

  Coeffs typical_quadric(std::array<float, 3>* centre) {
    const auto c = pt(10);
    *centre = c;
    const float rad = uni(0.2, 4);
    switch (below(7)) {
      case 0: return shape(c, {1, 1, 1}, rad * rad, false);
      case 1: return shape(c, {uni(0.1, 3), uni(0.1, 3), uni(0.1, 3)}, rad, r.coin());
      case 2: return shape(c, {1, 1, 0}, rad * rad, false);
      case 3: return shape(c, {1, 1, -1}, 0, false);
      case 4: return shape(c, {1, 1, -1}, r.coin() ? rad : -rad, false);
      case 5: {
        Coeffs s{};
        s[3] = uni(-1, 1), s[6] = uni(-1, 1), s[8] = uni(-1, 1), s[9] = uni(-10, 10);
        return s;
      }
      default: {
        Coeffs s = shape(c, {1, 1, 0}, 0, false);
        s[8] = -0.5F;
        return s;
      }
    }
  }

  vectors::Vector make(Family fam) {
    vectors::Vector v;
    v.id = family_name(fam);
    std::array<float, 3> centre{};
    const int nq = 1 + below(fam == Family::kTypical ? 4 : 2);
    for (int i = 0; i < nq; ++i) v.quads.push_back(typical_quadric(&centre));
    auto& o = v.ray.origin;
    auto& d = v.ray.direction;
    o = pt(20);
    for (std::size_t k = 0; k < 3; ++k) d[k] = centre[k] - o[k] + uni(-1, 1);
    switch (fam) {
      case Family::kTypical: break;
      case Family::kANearZero: {  // direction near the asymptotic cone of x^2 + y^2 - z^2
        const auto c = pt(5);
        v.quads[0] = shape(c, {1, 1, -1}, uni(-1, 1), false);
        const double th = r.uniform(0, 6.283185307179586);
        d = {static_cast<float>(std::cos(th)), static_cast<float>(std::sin(th)), 1.0F + tiny(8, 30)};
        if (r.coin(0.3)) d[2] = std::nextafter(1.0F, r.coin() ? 2.0F : 0.0F);
        break;
      }
      case Family::kDiscNearZero: {  // grazing a sphere
        const auto c = pt(5);
        const float rad = uni(0.5, 3);
        v.quads[0] = shape(c, {1, 1, 1}, rad * rad, false);
        d = {1, tiny(20, 40), 0};
        o = {c[0] - uni(2, 20), c[1] + rad * (1 + tiny(6, 30)), c[2] + tiny(10, 30)};
        if (r.coin(0.2)) o[1] = c[1] + rad;
        break;
      }
      case Family::kRootsNearEps: {  // origin about eps in front of (or behind) the surface
        const auto c = pt(5);
        const float rad = uni(0.5, 3);
        v.quads[0] = shape(c, {1, 1, 1}, rad * rad, false);
        if (r.coin(0.3)) v.quads[0] = shape(c, {-1, -1, -1}, -rad * rad, false);
        d = {1, 0, tiny(20, 40)};
        const double t = 0.0008 * (1 + static_cast<double>(tiny(6, 24)));
        o = {static_cast<float>(c[0] - rad - (r.coin() ? t : -t)), c[1], c[2]};
        if (r.coin()) o[0] = static_cast<float>(c[0] + rad - t);
        break;
      }
      case Family::kCancellation: {  // B^2 >> 4AC: one root near 0, the other far
        if (r.coin()) {
          // a x^2 + 2 d x + j from the origin along x: A, B, C exact floats
          Coeffs s{};
          s[0] = uni(0.5, 2);
          s[3] = -uni(0.5, 2);
          s[9] = static_cast<float>(std::ldexp(r.uniform(0.5, 1), -below(22)));
          v.quads[0] = s;
          o = {0, 0, 0};
          d = {1, 0, 0};
        } else {
          const auto c = pt(5);
          const float rad = uni(1, 100);
          v.quads[0] = shape(c, {1, 1, 1}, rad * rad, false);
          const double delta = rad * std::ldexp(r.uniform(1, 2), -(2 + below(20)));
          d = {1, tiny(10, 30), tiny(10, 30)};
          o = {static_cast<float>(c[0] - rad - delta), c[1], c[2]};
        }
        break;
      }
      case Family::kExponentSpan: {
        for (auto& q : v.quads) {
          const int k = -100 + below(200);
          for (auto& w : q) w = std::ldexp(w, k);
        }
        const int m = -50 + below(100);
        for (auto& w : d) w = std::ldexp(w, m);
        if (r.coin()) {
          const int p = -50 + below(100);
          for (auto& w : o) w = std::ldexp(w, p);
        }
        break;
      }
      case Family::kSubnormal: {
        for (auto& q : v.quads)
          for (auto& w : q)
            if (r.coin(0.3)) w = subnormal();
        for (auto& w : d)
          if (r.coin(0.3)) w = subnormal();
        for (auto& w : o)
          if (r.coin(0.3)) w = subnormal();
        break;
      }
      case Family::kMixedRay: {  // components of very different magnitudes
        for (auto& w : d) w = std::ldexp(w, -40 + below(60));
        for (auto& w : o) w = std::ldexp(w, -30 + below(40));
        break;
      }
      case Family::kNearCap: {
        if (r.coin()) {
          Coeffs s{};
          s[0] = 1;
          s[9] = -std::bit_cast<float>(std::bit_cast<std::uint32_t>(1.0e12F) + r.next_u32() % 64u - 32u);
          v.quads[0] = s;
          o = {0, 0, 0};
          d = {1, 0, 0};
        } else {
          const auto c = pt(5);
          v.quads[0] = shape({c[0] + 1.0e6F, c[1], c[2]}, {1, 1, 1}, uni(0.1, 4), false);
          o = c;
          d = {1, tiny(20, 30), 0};
        }
        break;
      }
      case Family::kNearTie: {  // two spheres a few ulps apart
        const auto c = pt(5);
        const float rad = uni(0.5, 3);
        Coeffs s1 = shape(c, {1, 1, 1}, rad * rad, false), s2 = s1;
        s2[9] = std::bit_cast<float>(std::bit_cast<std::uint32_t>(s2[9]) + r.next_u32() % 9u - 4u);
        v.quads = {s1, s2};
        if (r.coin()) v.quads.push_back(typical_quadric(&centre));
        o = {c[0] - uni(2, 20), c[1] + uni(-0.5, 0.5) * rad, c[2]};
        d = {1, uni(-0.01, 0.01), 0};
        break;
      }
      case Family::kRandomBits: {
        for (auto& w : o) w = finite_bits();
        for (auto& w : d) w = finite_bits();
        for (auto& q : v.quads)
          for (auto& w : q) w = r.coin() ? 0.0F : finite_bits();
        break;
      }
    }
    v.num_quads = static_cast<std::int32_t>(v.quads.size());
    return v;
  }
};

// ---- Conditioning ------------------------------------------------------------
// One quadric and one ray along one conditioning parameter of
// docs/error-analysis.md. The draws from `r` are part of the interface: the
// sweeps' output files are reproducible from their seed.

using Vec3 = std::array<double, 3>;

// A random unit vector (rejection from the cube: uniform on the sphere).
inline Vec3 random_unit(vectors::Rng& r) {
  for (;;) {
    Vec3 w{};
    double q = 0;
    for (auto& x : w) x = r.uniform(-1, 1), q += x * x;
    if (q < 1 && q > 0.01) {
      for (auto& x : w) x /= std::sqrt(q);
      return w;
    }
  }
}

// The sphere |p - c|^2 = rad^2: a = e = h = 1, d, g, i = -c, j = |c|^2 - rad^2
// (j computed in double, then rounded).
inline Coeffs sphere(const std::array<float, 3>& c, double rad) {
  const double cc = double(c[0]) * c[0] + double(c[1]) * c[1] + double(c[2]) * c[2];
  return {1, 0, 0, -c[0], 1, 0, -c[1], 1, -c[2], static_cast<float>(cc - rad * rad)};
}

// The vector of one quadric and the ray o + t d (rounded to float).
inline Vector single(const Coeffs& q, const Vec3& o, const Vec3& d) {
  Vector v;
  v.num_quads = 1;
  v.quads.push_back(q);
  for (std::size_t i = 0; i < 3; ++i) {
    v.ray.origin[i] = static_cast<float>(o[i]);
    v.ray.direction[i] = static_cast<float>(d[i]);
  }
  return v;
}

// Grazing angle: the unit sphere at 0, a random hit point nv on it, the ray
// at angle theta to the tangent plane there (direction cos(theta) tv -
// sin(theta) nv, tv a random unit tangent), from L in [2, 4] before the hit.
// Exact disc = 4 A^2 sin^2(theta).
inline Vector grazing(double theta, vectors::Rng& r) {
  const Vec3 nv = random_unit(r);
  Vec3 tv{};
  for (;;) {
    const Vec3 w = random_unit(r);
    double dot = 0, q = 0;
    for (std::size_t i = 0; i < 3; ++i) dot += w[i] * nv[i];
    for (std::size_t i = 0; i < 3; ++i) tv[i] = w[i] - dot * nv[i], q += tv[i] * tv[i];
    if (q > 0.01) {
      for (auto& x : tv) x /= std::sqrt(q);
      break;
    }
  }
  const double L = r.uniform(2, 4);
  Vec3 o{}, d{};
  for (std::size_t i = 0; i < 3; ++i) {
    d[i] = std::cos(theta) * tv[i] - std::sin(theta) * nv[i];
    o[i] = nv[i] - L * d[i];
  }
  return single(sphere({0, 0, 0}, 1), o, d);
}

// Distance from the origin: the unit sphere centred at distance D from the
// coordinate origin (centre rounded to float: -q[3], -q[6], -q[8]), the ray's
// origin 3 from the centre, aimed within 0.7 of it (C and disc cancel ~ D^2).
inline Vector distance(double D, vectors::Rng& r) {
  const Vec3 cu = random_unit(r), wu = random_unit(r);
  std::array<float, 3> c{};
  for (std::size_t i = 0; i < 3; ++i) c[i] = static_cast<float>(D * cu[i]);
  Vec3 o{}, d{};
  for (std::size_t i = 0; i < 3; ++i) {
    o[i] = c[i] + 3 * wu[i];
    d[i] = -3 * wu[i] + r.uniform(-0.4, 0.4);
  }
  return single(sphere(c, 1), o, d);
}

// Near a double root: the unit sphere, centre on the 1/4 grid of [-4, 4]^3
// (every coefficient exact), the ray along +x at height 1 - h above the
// centre, h in [h_nominal, 2 h_nominal) (a power of two would make every
// rounding exact; h_nominal = 0: the exact tangent, exact disc 0), from L in
// [64, 128] before it. Exact disc ~ 8h; B = 2 (ox - cx) exact.
inline Vector double_root(double h_nominal, vectors::Rng& r) {
  const std::array<float, 3> c{static_cast<float>(std::round(r.uniform(-16, 16)) / 4),
                               static_cast<float>(std::round(r.uniform(-16, 16)) / 4),
                               static_cast<float>(std::round(r.uniform(-16, 16)) / 4)};
  const double L = r.uniform(64, 128);
  return single(sphere(c, 1), {c[0] - L, c[1] + 1 - h_nominal * r.uniform(1, 2), c[2]}, {1, 0, 0});
}

inline const core::Profile& profile_for(std::uint64_t i) {
  static const core::Profile ps[] = {
      *core::find_preset("intended"), *core::find_preset("hw-ftz"), *core::find_preset("hw-ftz-float-eps"),
      *core::find_preset("lp64-odd"), *core::find_preset("csim-lp64")};
  return ps[i % 5];
}

}  // namespace quadcheck::vectors::stress
