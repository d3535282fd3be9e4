// tests/oracle: helpers shared by the oracle tests.
#pragma once

#include <bit>
#include <cstdint>
#include <initializer_list>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::oracle::testing {

inline float f(std::uint32_t u) { return std::bit_cast<float>(u); }
inline std::uint32_t u(float x) { return std::bit_cast<std::uint32_t>(x); }

// Coefficients in the listing's order a b c d e f g h i j.
inline vectors::Vector make(std::initializer_list<vectors::Coeffs> quads, core::Ray ray) {
  vectors::Vector v;
  v.id = std::string(1, 't');
  v.ray = ray;
  v.quads.assign(quads.begin(), quads.end());
  v.num_quads = static_cast<std::int32_t>(v.quads.size());
  return v;
}

// The core model's result for v: what the kernel computes under `p`.
inline vectors::Result model_result(const vectors::Vector& v, const core::Profile& p = {}) {
  return vectors::core_result(v.id, core::evaluate(v.input(), p));
}

// Unit sphere x^2 + y^2 + z^2 - 1 = 0 (and its negation).
inline constexpr vectors::Coeffs kSphere{1, 0, 0, 0, 1, 0, 0, 1, 0, -1};
inline constexpr vectors::Coeffs kNegSphere{-1, 0, 0, 0, -1, 0, 0, -1, 0, 1};

}  // namespace quadcheck::oracle::testing
