// quadcheck solver: the model's arithmetic on SMT terms (z3, theory QF_FP).
//
// SymOps<S, N> is an arithmetic policy like core::ArithPolicy<S, N>
// (core/arith.hpp), whose values are z3 terms instead of floats. The kernel's
// templates in core/kernel.hpp (quadratic, quad_path, nearest_step, hit_path)
// and core/invsqrt.hpp (inv_sqrt_traced) run unchanged on it, so the terms
// follow the model's evaluation order by construction.
//
// What is modelled (docs/solver.md):
//  - every float operation: IEEE binary32, round to nearest even (add, sub,
//    mul, div, sqrt); unary minus as a sign-bit flip, NaNs included;
//  - `t < 0.0008` with the double literal: t widened to binary64 (exact) and
//    compared with the binary64 0.0008 (eps=double), or against
//    float(0.0008) (eps=float);
//  - flush-to-zero (sub=ftz): subnormal operands (at load) and results to a
//    zero of their sign, as the model does (after IEEE rounding);
//  - NaN encodings: nan=canonical (0x7FC00000), nan=x86 (first NaN operand,
//    quieted, else 0xFFC00000), carried beside each term as a 32-bit vector;
//  - calcInvSqRoot's bit trick on the 32-bit encoding, both reads.
#pragma once

#include <z3++.h>

#include <array>
#include <cstdint>
#include <vector>

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/solver/mutant.hpp"
#include "quadcheck/variants/variants.hpp"

namespace quadcheck::solver {

// The z3 context the policies build terms in, for the current thread; set by a
// Scope. (The policies are static, as the model's are, so the context is not
// an argument.)
class Scope {
 public:
  // fold: simplify every term as it is made (concrete inputs give constants,
  // and decisions on constants build one branch only).
  explicit Scope(z3::context& ctx, bool fold = false);
  ~Scope();
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;
};
z3::context& ctx();
bool folding();

// One float of the kernel: its value as a binary32 term, and the 32-bit
// encoding it has when the value is NaN (SMT's floating-point NaN has none).
struct Sym {
  z3::expr f;
  z3::expr nan;
  Sym() : f(ctx()), nan(ctx()) {}
  Sym(z3::expr value, z3::expr nan_bits) : f(std::move(value)), nan(std::move(nan_bits)) {}
};

z3::sort fp32();
z3::expr bv32(std::uint32_t u);
// A buffer word given by its encoding (a 32-bit vector term).
Sym from_word(const z3::expr& bits);
// A buffer word fixed to a float's encoding.
Sym from_float(float x);
// The 32-bit encoding of a value.
z3::expr word(const Sym& x);
// The bit trick of calcInvSqRoot on the encoding (found by core::inv_sqrt_traced
// through argument-dependent lookup; the float version is core::invsqrt_estimate).
Sym invsqrt_estimate(const Sym& n, core::InvSqrtRead read, std::uint32_t beyond);

Sym merge(const z3::expr& c, const Sym& a, const Sym& b);
z3::expr merge(const z3::expr& c, const z3::expr& a, const z3::expr& b);
z3::expr fold(const z3::expr& e);

namespace detail {
// The path condition of the branch being built (conjunction of the enclosing
// choose conditions): the symbolic trace records each branch's values under it.
std::vector<z3::expr>& path();
z3::expr path_condition();
z3::expr rne();
}  // namespace detail

template <core::Subnormals S, core::NanEncoding N>
struct SymOps {
  using ValueOnly = SymOps<S, core::NanEncoding::kHost>;

  static Sym flush(const Sym& x) {
    if constexpr (S == core::Subnormals::kFlushToZero) {
      // x * +0 is a zero with x's sign for every finite x.
      const z3::expr zero = ctx().fpa_val(0.0F);
      const z3::expr mul0(ctx(), Z3_mk_fpa_mul(ctx(), detail::rne(), x.f, zero));
      return Sym{fold(z3::ite(x.f.mk_is_subnormal(), mul0, x.f)), x.nan};
    } else {
      return x;
    }
  }
  static Sym load(const Sym& x) { return flush(x); }
  static Sym constant(float c) { return from_float(c); }
  static Sym from_int(int v) { return from_float(static_cast<float>(v)); }

  static Sym out(const z3::expr& r, const Sym& a, const Sym& b) {
    z3::expr nan = bv32(core::kCanonicalNan);
    if constexpr (N == core::NanEncoding::kX86) {
      nan = z3::ite(a.f.mk_is_nan(), a.nan | bv32(core::kQuietBit),
                    z3::ite(b.f.mk_is_nan(), b.nan | bv32(core::kQuietBit), bv32(core::kX86DefaultNan)));
    }
    return flush(Sym{fold(r), fold(nan)});
  }
  static Sym add(const Sym& a, const Sym& b) {
    return out(z3::expr(ctx(), Z3_mk_fpa_add(ctx(), detail::rne(), a.f, b.f)), a, b);
  }
  static Sym sub(const Sym& a, const Sym& b) {
    return out(z3::expr(ctx(), Z3_mk_fpa_sub(ctx(), detail::rne(), a.f, b.f)), a, b);
  }
  static Sym mul(const Sym& a, const Sym& b) {
    return out(z3::expr(ctx(), Z3_mk_fpa_mul(ctx(), detail::rne(), a.f, b.f)), a, b);
  }
  static Sym div(const Sym& a, const Sym& b) {
    return out(z3::expr(ctx(), Z3_mk_fpa_div(ctx(), detail::rne(), a.f, b.f)), a, b);
  }
  static Sym sqrt(const Sym& a) { return out(z3::expr(ctx(), Z3_mk_fpa_sqrt(ctx(), detail::rne(), a.f)), a, a); }
  static Sym neg(const Sym& a) { return Sym{fold(-a.f), fold(a.nan ^ bv32(core::kSignBit))}; }

  static z3::expr eq(const Sym& a, const Sym& b) { return fold(z3::fp_eq(a.f, b.f)); }
  static z3::expr ne(const Sym& a, const Sym& b) { return fold(!z3::fp_eq(a.f, b.f)); }
  static z3::expr lt(const Sym& a, const Sym& b) { return fold(a.f < b.f); }
  static z3::expr gt(const Sym& a, const Sym& b) { return fold(a.f > b.f); }
  static z3::expr lt_double(const Sym& a, double c) { return fold(widen(a) < ctx().fpa_val(c)); }
  static z3::expr gt_double(const Sym& a, double c) { return fold(widen(a) > ctx().fpa_val(c)); }

  template <typename F, typename G>
  static auto choose(const z3::expr& c, F&& then_branch, G&& else_branch) {
    if (c.is_true()) return then_branch();
    if (c.is_false()) return else_branch();
    auto& p = detail::path();
    p.push_back(c);
    auto a = then_branch();
    p.back() = !c;
    auto b = else_branch();
    p.pop_back();
    return merge(c, a, b);
  }
  static z3::expr both(const z3::expr& a, const z3::expr& b) { return fold(a && b); }
  template <typename T>
  static void assign_if(const z3::expr& c, T& dst, const T& src) {
    dst = merge(c, src, dst);
  }
  static z3::expr index(int x) { return ctx().bv_val(x, 8); }
  static z3::expr tag(core::Branch b) { return ctx().bv_val(static_cast<unsigned>(b), 8); }

 private:
  static z3::expr widen(const Sym& a) {
    return z3::expr(ctx(), Z3_mk_fpa_to_fp_float(ctx(), detail::rne(), a.f, ctx().fpa_sort<64>()));
  }
};

// SymOps with the two hooks a kernel variant needs (variants/ops.hpp's
// FloatOps): Value, and rsqrt as FloatOps computes it (binary64 sqrt and
// division, each rounded once, then rounded to binary32, the profile's NaN
// and subnormal rules applied to the result).
template <core::Subnormals S, core::NanEncoding N>
struct SymVariantOps : SymOps<S, N> {
  using Value = Sym;
  using ValueOnly = SymVariantOps<S, core::NanEncoding::kHost>;
  static Sym rsqrt(const Sym& x);
};

// SymOps<S, N> -> SymVariantOps<S, N> (for with_sym_ops's callers).
template <typename>
struct VariantOpsOf;
template <core::Subnormals S, core::NanEncoding N>
struct VariantOpsOf<SymOps<S, N>> {
  using type = SymVariantOps<S, N>;
};

// t (a float term) compared with the binary64 `c` by `op`, t widened exactly
// (the symbolic form of solver::compare_double in mutant.hpp).
z3::expr compare_double(const Sym& t, Cmp op, double c);

template <core::Subnormals S, core::NanEncoding N>
Sym SymVariantOps<S, N>::rsqrt(const Sym& x) {
  const z3::sort f64 = ctx().fpa_sort<64>();
  const z3::expr r = detail::rne();
  const z3::expr d(ctx(), Z3_mk_fpa_to_fp_float(ctx(), r, x.f, f64));
  const z3::expr sq(ctx(), Z3_mk_fpa_sqrt(ctx(), r, d));
  const z3::expr inv(ctx(), Z3_mk_fpa_div(ctx(), r, ctx().fpa_val(1.0), sq));
  const z3::expr f(ctx(), Z3_mk_fpa_to_fp_float(ctx(), r, inv, fp32()));
  return SymOps<S, N>::out(f, x, x);
}

// Calls f.template operator()<SymOps<S, N>>() for the profile's policy.
template <typename F>
decltype(auto) with_sym_ops(const core::Profile& p, F&& f) {
  using core::NanEncoding;
  using core::Subnormals;
  if (p.sub == Subnormals::kIeee) {
    if (p.nan == core::NanMode::kX86) return f.template operator()<SymOps<Subnormals::kIeee, NanEncoding::kX86>>();
    return f.template operator()<SymOps<Subnormals::kIeee, NanEncoding::kCanonical>>();
  }
  if (p.nan == core::NanMode::kX86)
    return f.template operator()<SymOps<Subnormals::kFlushToZero, NanEncoding::kX86>>();
  return f.template operator()<SymOps<Subnormals::kFlushToZero, NanEncoding::kCanonical>>();
}

// ---- One kernel call on terms ------------------------------------------------

using SymQuad = std::array<Sym, core::layout::kCoeffsPerQuad>;

struct SymInput {
  std::array<Sym, core::layout::kOutWords> out_init;
  core::BasicRay<Sym> ray;
  std::vector<SymQuad> quads;  // num_quads = quads.size() (1..50)
};

// The model's trace of one quadric, as terms (branch: core::Branch as 8 bits).
using SymQuadTrace = core::BasicQuadTrace<Sym, z3::expr>;

struct SymOutput {
  std::array<z3::expr, core::layout::kOutWords> words;  // 32-bit encodings
  std::vector<SymQuadTrace> quads;
  z3::expr index;  // success_index, 8 bits, 0xFF for -1
  Sym t_final;
  z3::expr hit;
};

// The whole call under a profile (the listing's two loops and the hit).
SymOutput evaluate(const SymInput& in, const core::Profile& prof);

// The same call as kernel variant `spec` computes it (variants::candidate and
// variants::hit on SymVariantOps; `hoist`: C and the half gradient from the
// call's own origin, as variants::evaluate does), or, with `mutant`, the
// listing (spec must be variants::Spec{}) with that mutant's compare in place
// (MutantOps). The trace (quads) is left empty. Double-precision variants
// have no symbolic form: std::invalid_argument.
SymOutput evaluate_variant(const SymInput& in, const variants::Spec& spec, const core::Profile& prof,
                           const EpsMutant* mutant = nullptr);

}  // namespace quadcheck::solver
