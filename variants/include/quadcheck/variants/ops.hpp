// quadcheck variants: the arithmetics the kernel variants run on.
//
//  * FloatOps<Base>: a core policy (core::ArithPolicy, core/arith.hpp) with the
//    two hooks a variant needs beyond the listing's operators: rsqrt (a
//    correctly rounded 1/sqrt) and word (a value as an output float).
//  * DoubleOps: the same operators on doubles (each operation rounded once to
//    binary64), the words rounded to float at the end.
//  * CountOps<Base, kDatapath>: any of these, counting every float operator by
//    kind (the FPGA cost proxy). kDatapath = false counts what one run executes
//    (`choose` runs the branch taken); kDatapath = true runs both branches of
//    every decision, so a run counts each operator of the datapath once (an
//    HLS pipeline instantiates the operators of every branch).
// Loads, literals and the bit trick of calcInvSqRoot (an integer subtraction
// and shift) are not float operators and are not counted.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "quadcheck/core/arith.hpp"

namespace quadcheck::variants {

template <typename Base>
struct FloatOps : Base {
  using Value = float;
  // The same policy with the host's NaN encoding, for the per-quadric loop
  // (whose NaN bits cannot reach the words: core::evaluate_with does the same).
  using ValueOnly = FloatOps<typename Base::ValueOnly>;
  // 1/sqrt(x) correctly rounded to float: computed in double (sqrt and
  // division each rounded once to binary64), then rounded to float. Proven
  // correctly rounded on every positive float by tests/variants (exhaustive
  // over the binades [1, 4), to which every float input scales exactly).
  static float rsqrt(float x) { return Base::out(static_cast<float>(1.0 / std::sqrt(static_cast<double>(x))), x, x); }
  static float word(float x) { return x; }
  static float index_word(int i) { return Base::from_int(i); }
};

struct DoubleOps : core::ArithPolicy<core::Subnormals::kIeee, core::NanEncoding::kHost> {
  using Value = double;
  using ValueOnly = DoubleOps;
  static double load(float x) { return x; }
  static constexpr double constant(float c) { return c; }
  static constexpr double from_int(int v) { return v; }
  static double add(double a, double b) { return a + b; }
  static double sub(double a, double b) { return a - b; }
  static double mul(double a, double b) { return a * b; }
  static double div(double a, double b) { return a / b; }
  static double sqrt(double a) { return std::sqrt(a); }
  static double rsqrt(double a) { return 1.0 / std::sqrt(a); }
  static double neg(double a) { return -a; }
  static bool eq(double a, double b) { return a == b; }
  static bool ne(double a, double b) { return a != b; }
  static bool lt(double a, double b) { return a < b; }
  static bool gt(double a, double b) { return a > b; }
  static bool lt_double(double a, double c) { return a < c; }
  static bool gt_double(double a, double c) { return a > c; }
  static float word(double x) { return static_cast<float>(x); }
  static float index_word(int i) { return static_cast<float>(i); }
};

// Operator counts by kind. `add` counts additions and subtractions, `cmp`
// every comparison (==, !=, <, >, the epsilon compares), `cvt` the
// conversions of a computed value (double -> float words, the index -> float).
struct OpCounts {
  double add = 0, mul = 0, div = 0, sqrt = 0, cmp = 0, neg = 0, cvt = 0;
  double total() const { return add + mul + div + sqrt + cmp + neg + cvt; }
  OpCounts& operator+=(const OpCounts& o) {
    add += o.add, mul += o.mul, div += o.div, sqrt += o.sqrt, cmp += o.cmp, neg += o.neg, cvt += o.cvt;
    return *this;
  }
  OpCounts scaled(double s) const {
    return {add * s, mul * s, div * s, sqrt * s, cmp * s, neg * s, cvt * s};
  }
  friend bool operator==(const OpCounts&, const OpCounts&) = default;
};

// The counts of the calling thread (CountOps is static, as every policy is).
inline OpCounts& op_counts() {
  thread_local OpCounts c;
  return c;
}

template <typename Base, bool kDatapath = false>
struct CountOps : Base {
  using V = typename Base::Value;
  using ValueOnly = CountOps<typename Base::ValueOnly, kDatapath>;
  static V add(const V& a, const V& b) { return ++op_counts().add, Base::add(a, b); }
  static V sub(const V& a, const V& b) { return ++op_counts().add, Base::sub(a, b); }
  static V mul(const V& a, const V& b) { return ++op_counts().mul, Base::mul(a, b); }
  static V div(const V& a, const V& b) { return ++op_counts().div, Base::div(a, b); }
  static V sqrt(const V& a) { return ++op_counts().sqrt, Base::sqrt(a); }
  // 1/sqrt as an FPGA builds it: a square root and a division.
  static V rsqrt(const V& a) { return ++op_counts().sqrt, ++op_counts().div, Base::rsqrt(a); }
  static V neg(const V& a) { return ++op_counts().neg, Base::neg(a); }
  static bool eq(const V& a, const V& b) { return ++op_counts().cmp, Base::eq(a, b); }
  static bool ne(const V& a, const V& b) { return ++op_counts().cmp, Base::ne(a, b); }
  static bool lt(const V& a, const V& b) { return ++op_counts().cmp, Base::lt(a, b); }
  static bool gt(const V& a, const V& b) { return ++op_counts().cmp, Base::gt(a, b); }
  static bool lt_double(const V& a, double c) { return ++op_counts().cmp, Base::lt_double(a, c); }
  static bool gt_double(const V& a, double c) { return ++op_counts().cmp, Base::gt_double(a, c); }
  static float word(const V& x) {
    if constexpr (!std::is_same_v<V, float>) ++op_counts().cvt;
    return Base::word(x);
  }
  static float index_word(int i) { return ++op_counts().cvt, Base::index_word(i); }

  template <typename F, typename G>
  [[gnu::always_inline]] static auto choose(bool c, F&& then_branch, G&& else_branch) {
    if constexpr (kDatapath) {
      auto a = then_branch();
      auto b = else_branch();
      return c ? a : b;
    } else {
      return Base::choose(c, then_branch, else_branch);
    }
  }
};

}  // namespace quadcheck::variants
