// quadcheck core: one float operation at a time, under a profile's rules.
//
// Every operation of the kernel goes through one of these, so that the
// evaluation order is the listing's and the platform choices (subnormals, NaN
// encoding) are applied the same way everywhere. The value of a non-NaN result
// is the IEEE round-to-nearest-even result of the (flushed) operands, then
// flushed in FTZ mode; only the NaN encoding and the flushing differ between
// policies. FTZ here flushes a result that is subnormal after IEEE rounding;
// whether the Xilinx cores decide tininess before rounding (which differs only
// for exact results within half a subnormal ulp of FLT_MIN) is UNCONFIRMED.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/profile.hpp"

namespace quadcheck::core {

// How NaN results are encoded inside a policy: the profile's two modes, and
// kHost, whatever the host CPU produces. kHost is never a profile option: the
// model uses it only where a NaN's encoding cannot reach the output region (the
// per-quadric loop without a trace: a NaN candidate is never selected, and
// every decision on a NaN is the same whatever its bits).
enum class NanEncoding : std::uint8_t { kX86, kCanonical, kHost };

constexpr NanEncoding encoding_of(NanMode m) {
  return m == NanMode::kX86 ? NanEncoding::kX86 : NanEncoding::kCanonical;
}

// Every operand of an operation below is a value "in the policy's domain":
// a result of another operation, a constant of the listing, or a buffer word
// passed through load(). load() flushes subnormals in FTZ mode; results are
// flushed as they are made, so operands need no second look.
template <Subnormals S, NanEncoding N>
struct ArithPolicy {
  static constexpr Subnormals kSub = S;
  static constexpr NanEncoding kNan = N;
  // The same policy with host NaN encoding, for code whose NaN bits are unobservable.
  using ValueOnly = ArithPolicy<S, NanEncoding::kHost>;

  // A buffer word as an operator core sees it.
  static float load(float x) { return flush(x); }
  // A literal of the listing (2, 4, 0.5F, 1.5F: all normal, nothing to flush).
  static constexpr float constant(float c) { return c; }

  static float flush(float x) {
    if constexpr (S == Subnormals::kFlushToZero) {
      // |x| < FLT_MIN and not zero: zero with x's sign. Branch-free; NaN and
      // zero pass unchanged.
      return std::fabs(x) < std::numeric_limits<float>::min() ? std::copysign(0.0F, x) : x;
    } else {
      return x;
    }
  }

  // Result of an operation on a and b (C source order) as the core delivers it.
  static float out(float r, float a, float b) {
    if constexpr (N != NanEncoding::kHost) {
      if (r != r) [[unlikely]] {
        if constexpr (N == NanEncoding::kCanonical) {
          return from_bits(kCanonicalNan);
        } else {
          if (a != a) return from_bits(bits(a) | kQuietBit);
          if (b != b) return from_bits(bits(b) | kQuietBit);
          return from_bits(kX86DefaultNan);
        }
      }
    }
    return flush(r);
  }

  static float add(float a, float b) { return out(a + b, a, b); }
  static float sub(float a, float b) { return out(a - b, a, b); }
  static float mul(float a, float b) { return out(a * b, a, b); }
  static float div(float a, float b) { return out(a / b, a, b); }
  // sqrt of a float: C's double sqrt rounded back to float and C++'s float
  // overload give the same value (both correctly rounded) and the same NaN.
  static float sqrt(float a) { return out(std::sqrt(a), a, a); }
  // int -> float conversion of a constant in the listing (2, 4, 0, -1, the
  // index): exact for every value the kernel converts.
  static constexpr float from_int(int v) { return static_cast<float>(v); }

  // Comparisons: IEEE; NaN compares false.
  static bool eq(float a, float b) { return a == b; }
  static bool ne(float a, float b) { return a != b; }
  static bool lt(float a, float b) { return a < b; }
  static bool gt(float a, float b) { return a > b; }
  // `t < 0.0008` against the double literal: t widened to double (exact).
  static bool lt_double(float a, double c) { return static_cast<double>(a) < c; }
  static bool gt_double(float a, double c) { return static_cast<double>(a) > c; }

  // Unary minus: the sign bit flipped (float_bits.hpp).
  static float neg(float a) { return negate(a); }

  // Decisions, as the kernel templates (kernel.hpp) spell them so that a
  // symbolic arithmetic can run the same code (there: an if-then-else term).
  // The model's `choose` runs only the branch taken: the listing's early exits.
  template <typename F, typename G>
  [[gnu::always_inline]] static auto choose(bool c, F&& then_branch, G&& else_branch) {
    if (c) return then_branch();
    return else_branch();
  }
  static bool both(bool a, bool b) { return a && b; }
  // `if (c) dst = src;` as a branch, not a select: the scan's update is
  // rarely taken, and a conditional move would chain the iterations.
  template <typename T>
  static void assign_if(bool c, T& dst, const T& src) {
    if (c) dst = src;
  }
  // The kernel's int values (success_index) and the enum it records.
  static constexpr int index(int x) { return x; }
  template <typename E>
  static constexpr E tag(E e) { return e; }
};

template <Subnormals S, NanMode N>
using Arith = ArithPolicy<S, encoding_of(N)>;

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
