// quadcheck vectors: stress families, the adversarial vectors of the soundness
// and tightness tests of oracle::bound(). Typical scenes and the adversarial cases of the issue:
// A near 0, disc near 0, roots near eps, cancellation in -B + sqrt(disc),
// huge exponent spans, subnormals, rays with components of mixed magnitudes,
// candidates near the cap, near-ties between quadrics, random bit patterns.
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

inline const core::Profile& profile_for(std::uint64_t i) {
  static const core::Profile ps[] = {
      *core::find_preset("intended"), *core::find_preset("hw-ftz"), *core::find_preset("hw-ftz-float-eps"),
      *core::find_preset("lp64-odd"), *core::find_preset("csim-lp64")};
  return ps[i % 5];
}

}  // namespace quadcheck::vectors::stress
