// Helpers for the core unit tests: bit-pattern assertions with hex and
// hexfloat messages, and a small scene builder.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "quadcheck/core.hpp"

namespace qc_test {

namespace core = quadcheck::core;
namespace layout = quadcheck::core::layout;

inline std::string hexf(float x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%08x (%a)", static_cast<unsigned>(core::bits(x)),
                static_cast<double>(x));
  return buf;
}
inline std::string hexu(std::uint32_t u) { return hexf(core::from_bits(u)); }

// EXPECT_BITS(float_expr, uint32_expected): compares the encoding.
inline ::testing::AssertionResult BitsEq(const char* actual_expr, const char* expected_expr,
                                         float actual, std::uint32_t expected) {
  if (core::bits(actual) == expected) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual_expr << " is " << hexf(actual) << ", expected "
                                       << expected_expr << " = " << hexu(expected);
}
#define EXPECT_BITS(actual, expected) EXPECT_PRED_FORMAT2(::qc_test::BitsEq, actual, expected)
#define ASSERT_BITS(actual, expected) ASSERT_PRED_FORMAT2(::qc_test::BitsEq, actual, expected)

using Words = std::array<std::uint32_t, layout::kOutWords>;

inline ::testing::AssertionResult WordsEq(const char* actual_expr, const char* expected_expr,
                                          const core::Words8& actual, const Words& expected) {
  bool ok = true;
  std::string msg;
  for (std::size_t k = 0; k < layout::kOutWords; ++k) {
    const bool same = core::bits(actual[k]) == expected[k];
    ok = ok && same;
    msg += "\n  word " + std::to_string(k) + ": " + hexf(actual[k]) +
           (same ? "" : "   <-- expected " + hexu(expected[k]));
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual_expr << " differs from " << expected_expr << ":"
                                       << msg;
}
#define EXPECT_WORDS(actual, expected) EXPECT_PRED_FORMAT2(::qc_test::WordsEq, actual, expected)

// Ten coefficients a..j (layout::Coef order), all +0 by default.
struct Quad {
  std::array<float, layout::kCoeffsPerQuad> k{};
  Quad& set(layout::Coef c, float v) {
    k[c] = v;
    return *this;
  }
};

// Along the ray origin (0,0,0), direction (1,0,0) the quadric a=1 with d and j
// restricts to t^2 + 2d t + j: A = 1, B = 2d, C = j (every other term is a
// product with a zero ray component, and adding +-0 to a nonzero sum is exact).
// g and i enter only the gradient (n_y = g, n_z = i at a point on the x axis
// when b = c = e = f = h = 0).
inline Quad poly(float d, float j, float g = 0.0F, float i = 0.0F) {
  Quad q;
  q.set(layout::kA, 1.0F).set(layout::kD, d).set(layout::kJ, j).set(layout::kG, g).set(layout::kI, i);
  return q;
}

// Distinctive output-region words before the call: a NaN payload, -0, a
// signalling NaN, an infinity, a subnormal.
inline constexpr Words kOutInit{0x12345678u, 0x7FC12345u, 0x80000000u, 0xFF800001u,
                                0x7F800000u, 0x00000001u, 0xDEADBEEFu, 0x7FBFFFFFu};

// The words a miss leaves: -1.0f in word 0, words 1-7 untouched.
inline Words miss_words(const Words& init = kOutInit) {
  Words w = init;
  w[layout::kOutT] = 0xBF800000u;
  return w;
}

struct Scene {
  core::Ray ray{{0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}};
  Words out_init = kOutInit;
  std::vector<float> coeffs;
  std::int32_t num_quads = -1;  // -1: the number of quadrics added

  Scene& add(const Quad& q) {
    for (float k : q.k) coeffs.push_back(k);  // not insert(): g++ 12 -O3 warns falsely (-Wnonnull) there
    return *this;
  }
  core::KernelInput input() const {
    core::KernelInput in;
    for (std::size_t k = 0; k < layout::kOutWords; ++k) in.out_init[k] = core::from_bits(out_init[k]);
    in.ray = ray;
    in.num_quads =
        num_quads >= 0 ? num_quads : static_cast<std::int32_t>(coeffs.size() / layout::kCoeffsPerQuad);
    in.coeffs = std::span<const float>(coeffs);
    return in;
  }
  core::Output eval(const core::Profile& p = {}, core::Trace* tr = nullptr) const {
    return core::evaluate(input(), p, tr);
  }
};

inline core::Profile spec(const char* s) {
  const auto p = core::parse_profile(s);
  EXPECT_TRUE(p.has_value()) << s;
  return p.value_or(core::Profile{});
}

// calcInvSqRoot(1.0f) under the 32-bit reading, derived by hand (binary32,
// round to nearest even; checked step by step with an independent binary32
// emulation, not with the model):
//   F = 0x3F800000, F >> 1 = 0x1FC00000, y0 = 0x5F3759DF - 0x1FC00000 = 0x3F7759DF
//   n * 0.5F = 0x3F000000; (n*0.5)*y0 = 0x3EF759DF (exact halving);
//   ((n*0.5)*y0)*y0 = 0x3EEEFE8C; 1.5 - that = 0x3F84405D; y0 * that = 0x3F7F910F
// For n = 4^k the estimate is y0 * 2^-k exactly (the shift halves the exponent
// field), every step scales by a power of two, so calcInvSqRoot(4^k) =
// 0x3F7F910F * 2^-k, i.e. bits 0x3F7F910F - (k << 23).
inline constexpr std::uint32_t kR1 = 0x3F7F910Fu;
inline constexpr std::uint32_t kMinusR1 = 0xBF7F910Fu;

}  // namespace qc_test
