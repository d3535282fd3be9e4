// quadcheck vectors: structured vectors from a byte string (the generator of
// the fuzz targets fuzz_kernel_diff and fuzz_oracle_judge and of their seed
// corpora; any byte string, the empty one included, is one vector).
//
// Byte layout (every read past the end yields zero bytes, so every input,
// the empty one included, decodes to exactly one vector):
//
//   byte 0, bit 0 = 0  RAW mode:
//     byte 1            the count: c < 0xF8 -> num_quads = c % (max_quads + 1);
//                       c >= 0xF8 -> num_quads = -(c - 0xF7) (a domain test)
//     byte 2            bit 0: out_init is given (8 words follow the ray)
//     6 x u32           ray px py pz dx dy dz, raw binary32 bit patterns
//     [8 x u32]         out_init
//     10 x u32 per quadric, raw bit patterns
//   byte 0, bit 0 = 1  STRUCTURED mode (degenerate and ill-conditioned cases):
//     byte 1            number of quadrics, % (max_quads + 1)
//     byte 2            the scene scale 2^s, s = (int8)byte % 64 (applied to
//                       positions and constant terms of the exact builders)
//     ray recipe        one byte of kind (RayKind) and its parameters
//     per quadric       one byte of kind (QuadKind) and its parameters
//     byte              number of perturbations, % 8; each: a word (ray or
//                       coefficient, by index) and an edit (a few ulps up or
//                       down, a sign flip, a special value, a power of two)
//     byte              out_init: 0 = all +0 (the default), else specials
//
// Floats are always built from bit patterns or exact small-integer formulas:
// FuzzedDataProvider-style float decoding would almost never reach subnormals,
// NaNs or the few ulps around a threshold.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/layout.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors::bytes {

namespace core = quadcheck::core;
namespace layout = quadcheck::core::layout;

// Reads the input front to back; zeros after its end.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  std::uint8_t u8() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  std::uint32_t u32() {  // little-endian; the bytes past the end read as 0
    if (n_ >= 4) {  // the common case in one step (a fuzz target reads up to 2,000 words per input)
      const std::uint32_t v = static_cast<std::uint32_t>(p_[0]) | static_cast<std::uint32_t>(p_[1]) << 8 |
                              static_cast<std::uint32_t>(p_[2]) << 16 | static_cast<std::uint32_t>(p_[3]) << 24;
      p_ += 4, n_ -= 4;
      return v;
    }
    std::uint32_t v = 0;
    for (unsigned k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(u8()) << (8 * k);
    return v;
  }
  std::int8_t s8() { return static_cast<std::int8_t>(u8()); }
  // A small integer in [lo, hi] from one byte.
  int small(int lo, int hi) { return lo + static_cast<int>(u8() % static_cast<unsigned>(hi - lo + 1)); }
  float bits() { return core::from_bits(u32()); }
  std::size_t left() const { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// Values that sit on the kernel's edges: zeros, infinities, NaNs with
// payloads and signs, subnormal extremes, FLT_MIN/MAX, the epsilon and its
// neighbours, float(1000000.1) and its neighbours, the inverse-sqrt magic.
inline float special(std::uint8_t k) {
  const auto sp = core::special_floats();  // core/float_bits.hpp
  return core::from_bits(sp[k % sp.size()].bits);
}

// 2^e as a float, e clamped to [-149, 127] (exact: subnormal powers included).
inline float pow2(int e) {
  e = std::clamp(e, -149, 127);
  return std::ldexp(1.0F, e);
}

enum class RayKind : std::uint8_t {
  kGrid,        // origin and direction small integers
  kAxis,        // from (-R, y0, z0) along +x: the exact builders' frame
  kRaw,         // six raw bit patterns
  kGrazing,     // along x with a 2^-k sideways component
  kSpecialOrigin,  // a grid ray with one component a special value
  kZeroDirection,  // direction all zeros (signed)
  kHuge,        // grid ray scaled by 2^k, |k| large (overflow, underflow)
  kFromEps,     // along x from a few ulps around -eps: roots near eps
};
inline constexpr int kRayKinds = 8;

enum class QuadKind : std::uint8_t {
  kSphere,       // centre and radius small integers (scaled): exact coefficients
  kPlane,        // no quadratic terms: A == 0 for every ray
  kPlanePair,    // (n1.p + k1)(n2.p + k2) with n1 perpendicular to the ray: A == 0 exactly
  kSquare,       // (n.p + k)^2: a double root, exact disc = 0
  kTangentSphere,// a sphere the ray touches (exact for grid/axis rays)
  kNearZeroA,    // a plane pair with one coefficient nudged by 2^-k: A tiny
  kEpsRoots,     // roots a few ulps around eps along x
  kCapRoot,      // a double root near float(1000000.1) along x
  kScaledCopy,   // the previous quadric times 2^k, k in [-150, 127]
  kRaw,          // ten raw bit patterns
  kSpecialSphere,// a sphere with one coefficient replaced by a special value
  kGeneral,      // ten small integers: negated spheres, hyperboloids, cones
};
inline constexpr int kQuadKinds = 12;

struct Builder {
  Bytes& in;
  float scale = 1.0F;

  // A small integer in [-8, 7] as a float (exact).
  float grid() { return static_cast<float>(in.small(-8, 7)); }
  float grid_nonzero() {
    const int v = in.small(-4, 3);
    return static_cast<float>(v >= 0 ? v + 1 : v);
  }

  void ray(core::Ray& r) {
    auto& o = r.origin;
    auto& d = r.direction;
    switch (static_cast<RayKind>(in.u8() % kRayKinds)) {
      case RayKind::kGrid:
        for (auto& x : o) x = grid() * scale;
        for (auto& x : d) x = grid();
        if (d[0] == 0.0F && d[1] == 0.0F && d[2] == 0.0F) d[0] = 1.0F;
        break;
      case RayKind::kAxis:
        o = {-static_cast<float>(in.small(1, 16)) * scale, grid() * scale, grid() * scale};
        d = {1.0F, 0.0F, 0.0F};
        break;
      case RayKind::kRaw:
        for (auto& x : o) x = in.bits();
        for (auto& x : d) x = in.bits();
        break;
      case RayKind::kGrazing: {
        o = {-8.0F * scale, grid() * scale, grid() * scale};
        const float side = pow2(-in.small(1, 60));
        d = {1.0F, in.u8() & 1 ? -side : side, 0.0F};
        break;
      }
      case RayKind::kSpecialOrigin: {
        for (auto& x : o) x = grid() * scale;
        for (auto& x : d) x = grid();
        const std::size_t w = in.u8() % 6;
        (w < 3 ? o[w] : d[w - 3]) = special(in.u8());
        break;
      }
      case RayKind::kZeroDirection:
        for (auto& x : o) x = grid() * scale;
        for (auto& x : d) x = in.u8() & 1 ? -0.0F : 0.0F;
        break;
      case RayKind::kHuge: {
        const float s = pow2(in.small(-140, 127));
        for (auto& x : o) x = grid() * s;
        for (auto& x : d) {
          const float g = grid();
          x = in.u8() & 1 ? g * s : g;
        }
        break;
      }
      case RayKind::kFromEps:
        o = {core::step_ulps(-static_cast<float>(core::kEpsilon), in.small(-4, 4)), 0.0F, 0.0F};
        d = {1.0F, 0.0F, 0.0F};
        break;
    }
  }

  // The symmetric product of two planes (n1.p + k1)(n2.p + k2) as the ten
  // coefficients a b c d e f g h i j (off-diagonal terms halved).
  static void plane_product(vectors::Coeffs& q, const std::array<float, 4>& u, const std::array<float, 4>& w) {
    auto sym = [&](std::size_t x, std::size_t y) { return 0.5F * (u[x] * w[y] + u[y] * w[x]); };
    q[layout::kA] = u[0] * w[0];
    q[layout::kB] = sym(0, 1);
    q[layout::kC] = sym(0, 2);
    q[layout::kD] = sym(0, 3);
    q[layout::kE] = u[1] * w[1];
    q[layout::kF] = sym(1, 2);
    q[layout::kG] = sym(1, 3);
    q[layout::kH] = u[2] * w[2];
    q[layout::kI] = sym(2, 3);
    q[layout::kJ] = u[3] * w[3];
  }

  static void sphere(vectors::Coeffs& q, const std::array<float, 3>& c, float r2) {
    q = {};
    q[layout::kA] = q[layout::kE] = q[layout::kH] = 1.0F;
    q[layout::kD] = -c[0];
    q[layout::kG] = -c[1];
    q[layout::kI] = -c[2];
    q[layout::kJ] = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - r2;
  }

  // A direction perpendicular to d (integer cross product with an axis).
  static std::array<float, 3> perpendicular(const std::array<float, 3>& d, int axis) {
    const std::array<float, 3> e{axis == 0 ? 1.0F : 0.0F, axis == 1 ? 1.0F : 0.0F, axis == 2 ? 1.0F : 0.0F};
    std::array<float, 3> n{d[1] * e[2] - d[2] * e[1], d[2] * e[0] - d[0] * e[2], d[0] * e[1] - d[1] * e[0]};
    if (n[0] == 0.0F && n[1] == 0.0F && n[2] == 0.0F) n = {0.0F, d[2], -d[1]};
    return n;
  }

  // (n1.p + k1)(n2.p + k2) with n1 perpendicular to d: A == 0 exactly.
  // (Every byte is read in its own statement or braced list: the order of
  // evaluation of function arguments and operands is unspecified in C++, and
  // an input must decode the same way in every build.)
  void plane_pair(vectors::Coeffs& q, const std::array<float, 3>& d) {
    const auto n1 = perpendicular(d, in.small(0, 2));
    const std::array<float, 4> u{n1[0], n1[1], n1[2], grid() * scale};
    const std::array<float, 4> w{grid(), grid(), grid(), grid() * scale};
    plane_product(q, u, w);
  }

  void quad(vectors::Coeffs& q, const vectors::Coeffs* prev, const core::Ray& r) {
    q = {};
    const auto& o = r.origin;
    const auto& d = r.direction;
    switch (static_cast<QuadKind>(in.u8() % kQuadKinds)) {
      case QuadKind::kSphere: {
        const std::array<float, 3> c{grid() * scale, grid() * scale, grid() * scale};
        const float rad = static_cast<float>(in.small(1, 8)) * scale;
        sphere(q, c, rad * rad);
        break;
      }
      case QuadKind::kPlane:
        q[layout::kD] = 0.5F * grid();
        q[layout::kG] = 0.5F * grid();
        q[layout::kI] = 0.5F * grid();
        q[layout::kJ] = grid() * scale;
        break;
      case QuadKind::kPlanePair: {
        plane_pair(q, d);
        break;
      }
      case QuadKind::kSquare: {
        const std::array<float, 4> n{grid(), grid(), grid(), grid() * scale};
        plane_product(q, n, n);
        break;
      }
      case QuadKind::kTangentSphere: {
        // centre = o + t d + u with u perpendicular to d; radius^2 = |u|^2.
        const float t = static_cast<float>(in.small(1, 8));
        auto u = perpendicular(d, in.small(0, 2));
        const float m = static_cast<float>(in.small(1, 4)) * scale;
        for (auto& x : u) x *= m;
        const std::array<float, 3> c{o[0] + t * d[0] + u[0], o[1] + t * d[1] + u[1], o[2] + t * d[2] + u[2]};
        sphere(q, c, u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        break;
      }
      case QuadKind::kNearZeroA: {
        plane_pair(q, d);
        const std::size_t k = in.u8() % 6;  // one of the quadratic coefficients a b c e f h
        static constexpr std::array<std::size_t, 6> kQuadratic{layout::kA, layout::kB, layout::kC,
                                                                layout::kE, layout::kF, layout::kH};
        const float size = pow2(-in.small(8, 80));
        const float nudge = in.u8() & 1 ? -size : size;
        q[kQuadratic[k]] = q[kQuadratic[k]] + nudge;
        break;
      }
      case QuadKind::kEpsRoots: {
        // (x - r0)(x - r1): a = 1, d = -(r0 + r1)/2, j = r0 r1.
        const float eps = static_cast<float>(core::kEpsilon);
        const float r0 = core::step_ulps(eps, in.small(-6, 6));
        const float r1 = in.u8() & 1 ? core::step_ulps(eps, in.small(-6, 6)) : grid();
        q[layout::kA] = 1.0F;
        q[layout::kD] = -0.5F * (r0 + r1);
        q[layout::kJ] = r0 * r1;
        break;
      }
      case QuadKind::kCapRoot: {
        const float R = core::step_ulps(core::kInitialTFinal, in.small(-4, 4));
        q[layout::kA] = 1.0F;
        q[layout::kD] = -R;
        q[layout::kJ] = R * R;
        q[layout::kG] = 0.5F * grid();
        break;
      }
      case QuadKind::kScaledCopy: {
        if (prev) q = *prev;
        else sphere(q, {0.0F, 0.0F, 0.0F}, 1.0F);
        const float s = pow2(in.small(-150, 127));
        for (auto& x : q) x *= s;
        break;
      }
      case QuadKind::kRaw:
        for (auto& x : q) x = in.bits();
        break;
      case QuadKind::kSpecialSphere: {
        const std::array<float, 3> c{grid() * scale, grid() * scale, grid() * scale};
        sphere(q, c, static_cast<float>(in.small(1, 16)) * scale * scale);
        const std::size_t k = in.u8() % layout::kCoeffsPerQuad;
        q[k] = special(in.u8());
        break;
      }
      case QuadKind::kGeneral:
        for (auto& x : q) x = grid();
        q[layout::kJ] *= scale * scale;
        break;
    }
  }

  // A few edits of single words: ulps up or down, sign flips, specials.
  void perturb(vectors::Vector& v) {
    const int edits = in.u8() % 8;
    for (int e = 0; e < edits; ++e) {
      const std::size_t words = 6 + v.quads.size() * layout::kCoeffsPerQuad;
      const std::size_t w = in.u8() % words;
      float& x = w < 3 ? v.ray.origin[w] : w < 6 ? v.ray.direction[w - 3]
                                                 : v.quads[(w - 6) / 10][(w - 6) % 10];
      const std::uint8_t op = in.u8();
      switch (op % 4) {
        case 0: x = core::step_ulps(x, static_cast<int>(op >> 2) % 9 - 4); break;
        case 1: x = core::negate(x); break;
        case 2: x = special(static_cast<std::uint8_t>(op >> 2)); break;
        default: x = x * pow2(static_cast<int>(op >> 2) - 32); break;
      }
    }
  }
};

// One vector from the bytes; at most max_quads quadrics (1..50).
inline vectors::Vector build_vector(Bytes& in, std::size_t max_quads) {
  vectors::Vector v;
  v.id = "fuzz";
  const std::uint8_t mode = in.u8();
  const std::uint8_t count = in.u8();
  if ((mode & 1u) == 0) {
    const bool with_out = (in.u8() & 1u) != 0;
    if (count >= 0xF8) {
      v.num_quads = -static_cast<std::int32_t>(count - 0xF7);
    } else {
      v.num_quads = static_cast<std::int32_t>(count % (max_quads + 1));
    }
    for (auto& x : v.ray.origin) x = in.bits();
    for (auto& x : v.ray.direction) x = in.bits();
    if (with_out)
      for (auto& x : v.out_init) x = in.bits();
    v.quads.resize(v.num_quads > 0 ? static_cast<std::size_t>(v.num_quads) : 0);
    for (auto& q : v.quads)
      for (auto& x : q) x = in.bits();
    return v;
  }
  Builder b{in};
  const std::size_t n = count % (max_quads + 1);
  b.scale = pow2(in.s8() % 64);
  b.ray(v.ray);
  v.quads.resize(n);
  for (std::size_t x = 0; x < n; ++x) b.quad(v.quads[x], x ? &v.quads[x - 1] : nullptr, v.ray);
  v.num_quads = static_cast<std::int32_t>(n);
  b.perturb(v);
  const std::uint8_t out = in.u8();
  if (out != 0)
    for (std::size_t k = 0; k < v.out_init.size(); ++k)
      v.out_init[k] = special(static_cast<std::uint8_t>(out + 7 * k));
  return v;
}

// A profile from one byte: the five presets, then variants of the options.
inline core::Profile pick_profile(Bytes& in) {
  const std::uint8_t k = in.u8();
  const std::size_t presets = core::kPresets.size();
  const std::size_t sel = static_cast<std::size_t>(k % 8);
  if (sel < presets) return core::kPresets[sel].profile;
  core::Profile p = core::kPresets[static_cast<std::size_t>(k >> 3) % presets].profile;
  switch (sel - presets) {
    case 0: p.eps = p.eps == core::EpsCompare::kDouble ? core::EpsCompare::kFloat : core::EpsCompare::kDouble; break;
    case 1: p.read = core::InvSqrtRead::kLp64; p.beyond = in.u32(); break;
    default: p.sub = p.sub == core::Subnormals::kIeee ? core::Subnormals::kFlushToZero : core::Subnormals::kIeee;
             p.nan = p.nan == core::NanMode::kX86 ? core::NanMode::kCanonical : core::NanMode::kX86; break;
  }
  return p;
}

// One line describing a vector in hex, for the message before an abort.
inline std::string describe(const vectors::Vector& v) {
  std::string s = "num_quads " + std::to_string(v.num_quads) + " ray";
  char w[12];
  auto add = [&](float x) {
    std::snprintf(w, sizeof w, " %08X", static_cast<unsigned>(core::bits(x)));
    s += w;
  };
  for (float x : v.ray.origin) add(x);
  for (float x : v.ray.direction) add(x);
  for (const auto& q : v.quads) {
    s += " | q";
    for (float x : q) add(x);
  }
  s += " | out_init";
  for (float x : v.out_init) add(x);
  return s;
}

}  // namespace quadcheck::vectors::bytes
