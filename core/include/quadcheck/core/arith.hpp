// quadcheck core: one float operation at a time, under a profile's rules.
//
// Every operation of the kernel goes through one of these, so that the
// evaluation order is the listing's and the platform choices (subnormals, NaN
// encoding) are applied the same way everywhere. The value of a non-NaN result
// is the IEEE round-to-nearest-even result (after flushing operands, in FTZ
// mode); only the NaN encoding and the flushing differ between policies.
#pragma once

#include <cmath>
#include <cstdint>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/profile.hpp"

namespace quadcheck::core {

template <Subnormals S, NanMode N>
struct Arith {
  static constexpr Subnormals kSub = S;
  static constexpr NanMode kNan = N;

  // Operand as the operator core sees it.
  static float in(float x) {
    if constexpr (S == Subnormals::kFlushToZero) {
      if (is_subnormal(x)) return from_bits(bits(x) & kSignBit);
    }
    return x;
  }

  // Result as the operator core delivers it. `a` and `b` are the (flushed)
  // operands in C source order, used only when the result is a NaN.
  static float out(float r, float a, float b) {
    if (r != r) [[unlikely]] {
      if constexpr (N == NanMode::kCanonical) {
        return from_bits(kCanonicalNan);
      } else {
        if (a != a) return from_bits(bits(a) | kQuietBit);
        if (b != b) return from_bits(bits(b) | kQuietBit);
        return from_bits(kX86DefaultNan);
      }
    }
    if constexpr (S == Subnormals::kFlushToZero) {
      if (is_subnormal(r)) return from_bits(bits(r) & kSignBit);
    }
    return r;
  }

  static float add(float a, float b) { a = in(a); b = in(b); return out(a + b, a, b); }
  static float sub(float a, float b) { a = in(a); b = in(b); return out(a - b, a, b); }
  static float mul(float a, float b) { a = in(a); b = in(b); return out(a * b, a, b); }
  static float div(float a, float b) { a = in(a); b = in(b); return out(a / b, a, b); }
  // sqrt of a float: C's double sqrt rounded back to float and C++'s float
  // overload give the same value (both correctly rounded) and the same NaN.
  static float sqrt(float a) { a = in(a); return out(std::sqrt(a), a, a); }
  // int -> float conversion of a constant in the listing (2, 4, -1, index):
  // exact for every value the kernel converts.
  static constexpr float from_int(int v) { return static_cast<float>(v); }

  // Comparisons: IEEE, on flushed operands; NaN compares false.
  static bool eq(float a, float b) { return in(a) == in(b); }
  static bool ne(float a, float b) { return in(a) != in(b); }
  static bool lt(float a, float b) { return in(a) < in(b); }
  static bool gt(float a, float b) { return in(a) > in(b); }
};

// Calls f.template operator()<Arith<S, N>>() for the profile's policy.
template <typename F>
decltype(auto) with_arith(const Profile& p, F&& f) {
  if (p.sub == Subnormals::kIeee) {
    if (p.nan == NanMode::kX86) return f.template operator()<Arith<Subnormals::kIeee, NanMode::kX86>>();
    return f.template operator()<Arith<Subnormals::kIeee, NanMode::kCanonical>>();
  }
  if (p.nan == NanMode::kX86)
    return f.template operator()<Arith<Subnormals::kFlushToZero, NanMode::kX86>>();
  return f.template operator()<Arith<Subnormals::kFlushToZero, NanMode::kCanonical>>();
}

}  // namespace quadcheck::core
