// quadcheck oracle, internal: the certified double filter.
//
// Stage 1 (semi-static, Shewchuk/CGAL style): A, B, C and disc in double
// with a proven bound on the absolute error, computed from the sums of the
// terms' magnitudes. Stage 2: outward-rounded double intervals for roots,
// hit point and normal. Whenever a bound cannot decide, the caller falls back
// to exact arithmetic (exact.hpp). Proofs below; summary in docs/oracle.md.
//
// Notation: u = 2^-53, gamma_n = n u / (1 - n u), fl() a double operation
// rounded to nearest. Standard model: fl(x op y) = (x op y)(1 + d), |d| <= u,
// whenever the result is normal or the operation is an addition (a subnormal
// sum is exact).
//
// No underflow, no overflow (finite float inputs). Every float is a multiple
// of 2^-149 with magnitude < 2^128. A product of two floats has at most 48
// significant bits: exact in double. Every term of A, B, C is a multiple of
// 2^-447 (three float factors) or of a coarser power (fewer factors, or the
// factor 2); rounding a multiple of 2^k to 53 bits gives a multiple of 2^k
// (either it is exact, or the ulp it rounds to exceeds 2^k), and so does
// a rounded sum. Hence every nonzero term, A^, B^, C^ and M^ is >= 2^-447 in
// magnitude, and B^ B^, 4 A^ C^ are multiples of 2^-894: all normal
// (2^-1022 is the smallest normal). Magnitudes: |terms| < 2^386, M^_A < 2^388,
// M^_B, M^_C < 2^391, the products in disc < 2^784: far below 2^1024.
// So the standard model holds for every value operation of stage 1.
#pragma once

#include <bit>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "quadcheck/core/kernel.hpp"

namespace quadcheck::oracle::detail {

// ---- Outward rounding ------------------------------------------------------

// Every double operation used in stage 2 (+, -, *, /, sqrt, and float->double)
// is correctly rounded, so the exact result lies within one ulp of the
// rounded one, in the subnormal range too: next_down(fl(x)) <= x <=
// next_up(fl(x)). Infinite or NaN endpoints make the caller fall back.
// next_up(x) is std::nextafter(x, +inf) for every x (NaN gives x back), on
// the encoding and without branches (the signs of interval ends are data,
// so a branch on them mispredicts; ~6% of reference()'s time on 50-quadric
// scenes): +1 on the encoding when the sign is clear, -1 when set; +-0
// gives the least subnormal; +inf and NaN stay.
inline double next_up(double x) {
  const std::uint64_t u = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t mag = u & 0x7FFF'FFFF'FFFF'FFFFULL;
  std::uint64_t r = u + 1 - ((u >> 63) << 1);
  r = mag == 0 ? 1 : r;
  r = (mag > 0x7FF0'0000'0000'0000ULL || u == 0x7FF0'0000'0000'0000ULL) ? u : r;
  return std::bit_cast<double>(r);
}
inline double next_down(double x) { return -next_up(-x); }

struct Iv {
  double lo, hi;
};

inline Iv iv_point(double x) { return {x, x}; }
inline bool iv_finite(const Iv& a) { return std::isfinite(a.lo) && std::isfinite(a.hi); }
inline bool iv_is_zero(const Iv& a) { return a.lo == 0 && a.hi == 0; }
inline bool iv_contains_zero(const Iv& a) { return a.lo <= 0 && a.hi >= 0; }

inline Iv iv_add(const Iv& a, const Iv& b) {
  if (iv_is_zero(a)) return b;  // exact
  if (iv_is_zero(b)) return a;
  return {next_down(a.lo + b.lo), next_up(a.hi + b.hi)};
}
inline Iv iv_neg(const Iv& a) { return {-a.hi, -a.lo}; }
inline Iv iv_sub(const Iv& a, const Iv& b) { return iv_add(a, iv_neg(b)); }
// a * k for a double k (exact point).
inline Iv iv_scale(const Iv& a, double k) {
  if (k == 0 || iv_is_zero(a)) return {0.0, 0.0};
  if (k > 0) return {next_down(a.lo * k), next_up(a.hi * k)};
  return {next_down(a.hi * k), next_up(a.lo * k)};
}
// min and max as single instructions (minsd/maxsd; std::fmin and std::fmax
// are library calls). Right only without NaN: the interval products and
// quotients below guard their operands, so every value compared is a finite
// product (or +-inf from overflow), never 0 * inf.
inline double dmin(double a, double b) { return b < a ? b : a; }
inline double dmax(double a, double b) { return a < b ? b : a; }
inline constexpr Iv kIvWhole{-INFINITY, INFINITY};

inline Iv iv_mul(const Iv& a, const Iv& b) {
  if (iv_is_zero(a) || iv_is_zero(b)) return {0.0, 0.0};
  if (!iv_finite(a) || !iv_finite(b)) return kIvWhole;
  const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
  return {next_down(dmin(dmin(p1, p2), dmin(p3, p4))), next_up(dmax(dmax(p1, p2), dmax(p3, p4)))};
}
inline Iv iv_sqr(const Iv& a) {
  if (!iv_finite(a)) return {0.0, INFINITY};
  const double l = a.lo * a.lo, h = a.hi * a.hi;
  if (iv_contains_zero(a)) return {0.0, next_up(dmax(l, h))};
  return {next_down(dmin(l, h)), next_up(dmax(l, h))};
}
// A divisor interval that contains zero gives the whole line (the four
// quotients would not enclose a/b: a sign-certain B can still have an
// interval that touches 0). 0 / b is exactly 0 (an exactly zero gradient
// component keeps its +0 word).
// With b of one sign, a / b is monotone in each argument, so the least and
// the greatest of the four endpoint quotients are known from the signs and
// two divisions suffice (for b > 0: lo = a.lo / (a.lo >= 0 ? b.hi : b.lo),
// hi = a.hi / (a.hi >= 0 ? b.lo : b.hi); for b < 0 mirrored). Rounding is
// monotone, so the rounded extreme is the extreme of the rounded four: the
// same bits as taking the min and max of all four (up to the sign of a zero
// quotient, which next_down and next_up map to the same double).
inline Iv iv_div(const Iv& a, const Iv& b) {
  if (!iv_finite(a) || !iv_finite(b) || iv_contains_zero(b)) return kIvWhole;
  if (iv_is_zero(a)) return {0.0, 0.0};
  if (b.lo > 0) return {next_down(a.lo / (a.lo >= 0 ? b.hi : b.lo)), next_up(a.hi / (a.hi >= 0 ? b.lo : b.hi))};
  return {next_down(a.hi / (a.hi >= 0 ? b.hi : b.lo)), next_up(a.lo / (a.lo >= 0 ? b.lo : b.hi))};
}
inline Iv iv_sqrt(const Iv& a) {  // a.lo >= 0
  return {dmax(0.0, next_down(std::sqrt(a.lo))), next_up(std::sqrt(a.hi))};
}

// Three-way decision of `x - k` for x in the interval: -1, +1, or 0 = unknown
// (the interval touches k; equality is left to exact arithmetic).
inline int iv_vs(const Iv& a, double k) {
  if (a.hi < k) return -1;
  if (a.lo > k) return 1;
  return 0;
}

// ---- Stage 1: A, B, C, disc with error bounds --------------------------------

struct FastCoeffs {
  double A, MA, eA;  // |A^ - A| <= eA; MA = fl(sum |terms|)
  double B, MB, eB;
  double C, MC, eC;
  double D, eD;      // disc
};

// A: six terms, each one rounding ((c x) is exact, (c x) y rounds once; the
// factor 2 is exact): t^_i = t_i (1 + d_i). Recursive summation adds five
// roundings: A^ = sum t_i (1 + theta_6), so |A^ - A| <= gamma_6 sum |t_i|.
// With |t_i| <= |t^_i| / (1 - u) and M^_A = fl(sum |t^_i|) >= (1 - gamma_5)
// sum |t^_i|: |A^ - A| <= gamma_6 / ((1 - u)(1 - gamma_5)) M^_A < 7u M^_A.
// We use eA = 8u M^_A (a power-of-two scaling: exact).
//
// B: B = 2 sum s_i, nine terms with at most two roundings each (b (px dy +
// dx py): the inner products are exact, the inner sum and the product round),
// eight additions: B^ = 2 sum s_i (1 + theta_10). With |s_i| <= |s^_i| /
// (1 - gamma_2) and M^_B = 2 fl(sum |s^_i|) >= 2 (1 - gamma_8) sum |s^_i|:
// |B^ - B| <= gamma_10 / ((1 - gamma_2)(1 - gamma_8)) M^_B < 11u M^_B.
// We use eB = fl(fl(3 M^_B) 2^-51) >= 12u (1 - u) M^_B > 11u M^_B.
//
// C: ten terms with at most one rounding each, nine additions: theta_10;
// |C^ - C| <= gamma_10 / ((1 - u)(1 - gamma_9)) M^_C < 11u M^_C; eC as eB.
//
// disc: D^ = fl(fl(B^ B^) - fl(fl(4 A^) C^)) (4 A^ exact). With
// |B^| <= M^_B, |A^| <= M^_A, |C^| <= M^_C (rounding is monotone, so
// |fl(sum x)| <= fl(sum |x|) term by term) and eA = a M^_A, eB = b M^_B,
// eC = c M^_C (a = 8u, b = c = 12u):
//   |D^ - D| <= |D^ - (B^^2 - 4 A^ C^)| + |B^^2 - B^2| + 4 |A^ C^ - A C|
//            <= gamma_2 (B^^2 + 4|A^ C^|) + eB (2|B^| + eB)
//               + 4 (|A^| eC + |C| eA)
//            <= (gamma_2 + 2b + b^2) M^_B^2 + 4 (gamma_2 + c + a + a c) M^_A M^_C
//            <= 26.01u M^_B^2 + 4 * 22.01u M^_A M^_C <= 27u (M^_B^2 + 4 M^_A M^_C).
// We use eD = fl(fl(7 X) 2^-51) with X = fl(fl(M^_B M^_B) + fl(fl(4 M^_A) M^_C));
// three roundings below the exact sum at most, so eD >= 28u (1 - u)^3 (...)
// > 27u (...). The bound computations cannot underflow (operands >= 2^-447).
// The sums of stage 1 in a binary floating type T (double here; binary128
// for the tight tier below), in one fixed order: A, B, C and disc, and the
// sums of the terms' magnitudes they are bounded by (X = M_B^2 + 4 M_A M_C).
template <typename T>
struct Stage1 {
  T A, MA, B, MB, C, MC, D, X;
};
inline double tabs(double x) { return std::fabs(x); }
__extension__ typedef __float128 Quad;  // IEEE binary128 (the tight tier below)
inline Quad tabs(Quad x) { return x < 0 ? -x : x; }
#include "stage1_sums.inc"  // stage1_of: the sums on T (a number or a vector of lanes)

template <typename T>
inline Stage1<T> stage1(const float* q, const core::Ray& ray) {
  T c[core::layout::kCoeffsPerQuad], o[3], dir[3];
  for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k) c[k] = q[k];
  for (std::size_t k = 0; k < 3; ++k) o[k] = ray.origin[k], dir[k] = ray.direction[k];
  return stage1_of<T>(c, o, dir, T(2), T(4), [](T x) { return tabs(x); });
}

// Stage 1 in double for quadrics 0..n-1 of coeffs (n <= kMaxQuads, ten
// floats each) at once, one quadric per SIMD lane (stage1_simd.cpp,
// Highway, the best target of the CPU): lane x holds stage1<double>(coeffs
// + 10 x, ray), bit for bit (the same operations in the same order; IEEE
// +, *, and |x| round alike in SIMD; never fused: -ffp-contract=off).
struct Stage1Lanes {
  static constexpr std::size_t kCap = 64;  // kMaxQuads rounded up to the widest vector (8 doubles)
  alignas(64) double A[kCap], MA[kCap], B[kCap], MB[kCap], C[kCap], MC[kCap], D[kCap], X[kCap];
  Stage1<double> at(std::size_t x) const { return {A[x], MA[x], B[x], MB[x], C[x], MC[x], D[x], X[x]}; }
};
void stage1_lanes(const float* coeffs, std::size_t n, const core::Ray& ray, Stage1Lanes* out);

inline FastCoeffs fast_coeffs_of(const Stage1<double>& s) {
  FastCoeffs r;
  r.A = s.A, r.MA = s.MA, r.eA = 0x1p-50 * s.MA;
  r.B = s.B, r.MB = s.MB, r.eB = (3 * s.MB) * 0x1p-51;
  r.C = s.C, r.MC = s.MC, r.eC = (3 * s.MC) * 0x1p-51;
  r.D = s.D, r.eD = (7 * s.X) * 0x1p-51;
  return r;
}
inline FastCoeffs fast_coeffs(const float* q, const core::Ray& ray) { return fast_coeffs_of(stage1<double>(q, ray)); }

// |x^ - x| <= e  ->  an interval holding x.
inline Iv iv_around(double x, double e) {
  if (e == 0) return {x, x};
  return {next_down(x - e), next_up(x + e)};
}

// Three-way sign with a bound: M == 0 means the value is exactly zero (every
// term is zero: no term underflows); |x^| > e decides; otherwise unknown (2).
// (T: double for stage 1, binary128 for the tight tier.)
template <typename T>
inline int sign_with_bound(T x, T e, T m) {
  if (m == 0) return 0;
  if (x > e) return 1;
  if (x < -e) return -1;
  return 2;
}

// ---- Stage 2: enclosures of the exact roots ----------------------------------

// sqrt(disc), t0 = (-B - sqrt disc)/(2A) and t1 = (-B + sqrt disc)/(2A) of
// the exact A, B, C, from stage 1's bounds, when the exact A != 0 and the
// exact disc >= 0. The disc enclosure is cut at 0; where the exact disc is
// negative the results are finite but enclose nothing meaningful (the
// callers: analyze only calls this for a certainly positive disc; a bound
// then has disc_sign at risk and check() leaves the roots undefined).
// q = -B - sign(B) sqrt(D)
// has no cancellation, and the roots are q/(2A) and 2C/q (their product is
// C/A): these identities hold for the exact values whatever the true sign of
// B, so the enclosures are valid; when q's enclosure contains 0 (B and disc
// both near 0) the textbook quotients are used instead. False when A's
// enclosure contains 0 or an enclosure is not finite.
struct RootEnclosure {
  Iv ds, t0, t1;
};
// The roots from enclosures of 2A (not containing 0), disc (cut at 0), B
// and 2C; bpos picks the sign in q (either choice is an identity).
inline bool enclose_roots_iv(const Iv& two_a, const Iv& disc, const Iv& bv, const Iv& two_c, bool bpos,
                             RootEnclosure* out) {
  if (iv_contains_zero(two_a)) return false;
  const Iv sq = iv_sqrt({dmax(0.0, disc.lo), dmax(0.0, disc.hi)});
  const Iv minus_b = iv_neg(bv);
  const Iv qv = bpos ? iv_sub(minus_b, sq) : iv_add(minus_b, sq);
  RootEnclosure r;
  r.ds = sq;
  if (!iv_contains_zero(qv)) {
    const Iv r1 = iv_div(qv, two_a);
    const Iv r2 = iv_div(two_c, qv);
    r.t0 = bpos ? r1 : r2;
    r.t1 = bpos ? r2 : r1;
  } else {
    r.t0 = iv_div(iv_sub(minus_b, sq), two_a);
    r.t1 = iv_div(iv_add(minus_b, sq), two_a);
  }
  if (!iv_finite(r.ds) || !iv_finite(r.t0) || !iv_finite(r.t1)) return false;
  *out = r;
  return true;
}

// Either tier's result: the signs of A, B, C and disc, and enclosures of
// their exact values.
struct CoeffEnclosure {
  int sa = 2, sb = 2, sc = 2, sd = 2;  // -1, 0, +1, or 2 = undecided (as sign_with_bound)
  Iv A, B, C, D;
  bool bpos = true;  // the computed B >= 0 (the sign used in q)
  bool disc_exact = false;  // sd == 0 is an exact zero disc (a double root), not just "B = C = 0"
};

// Stage 1's (the intervals enclose_roots uses).
inline CoeffEnclosure coeff_enclosure(const FastCoeffs& fc) {
  CoeffEnclosure c;
  c.sa = sign_with_bound(fc.A, fc.eA, fc.MA);
  c.sb = sign_with_bound(fc.B, fc.eB, fc.MB);
  c.sc = sign_with_bound(fc.C, fc.eC, fc.MC);
  c.sd = fc.MB == 0 && fc.MC == 0 ? 0 : sign_with_bound(fc.D, fc.eD, 1.0);  // disc == 0: only B = C = 0
  c.A = iv_around(fc.A, fc.eA), c.B = iv_around(fc.B, fc.eB), c.C = iv_around(fc.C, fc.eC);
  c.D = fc.eD == 0 ? Iv{fc.D, fc.D} : Iv{next_down(fc.D - fc.eD), next_up(fc.D + fc.eD)};
  c.bpos = fc.B >= 0;
  return c;
}

// The roots from either tier (exact A != 0, exact disc >= 0).
inline bool enclose_roots_from(const CoeffEnclosure& c, RootEnclosure* out) {
  return enclose_roots_iv(iv_scale(c.A, 2), c.D, c.B, iv_scale(c.C, 2), c.bpos, out);
}
// Stage 1's roots.
inline bool enclose_roots(const FastCoeffs& fc, RootEnclosure* out) {
  return enclose_roots_from(coeff_enclosure(fc), out);
}

// ---- The tight tier: stage 1 in binary128 ------------------------------------
//
// Where stage 1's double bounds cannot decide, or leave a root too wide for
// its words (grazing rays: disc << M_B^2, so 28u M_B^2 is large beside disc),
// the same sums run in binary128 (GCC/Clang __float128, IEEE binary128 with
// correctly rounded +, -, * in libgcc's soft-float; p = 113, u_q = 2^-113)
// before anything falls back to exact arithmetic.
//
// The proof of stage 1 holds word for word with u_q for u: it uses only the
// standard model and the absence of underflow and overflow, and binary128's
// range contains double's (every nonzero term >= 2^-447, the products in
// disc >= 2^-894, magnitudes < 2^784, all normal in binary128, whose smallest
// normal is 2^-16382). (It is even pessimistic: a product of three floats
// has at most 72 significant bits, so most terms are exact in binary128.)
// So |A^ - A| <= 7 u_q M_A, |B^ - B|, |C^ - C| <= 11 u_q M, and
// |D^ - D| <= 27 u_q X, with X^ as computed >= (1 - u_q)^3 X.
//
// Enclosures in double: with e = 16 u_q M_A (A), 24 u_q M (B, C) and
// 56 u_q X^ (disc), twice the bounds used in double, fl_q(x^ + e) >= x:
// the margin e - (the bound) exceeds the rounding of the sum x^ + e, at
// most u_q |x^ + e| (|x^| <= M^ by monotone rounding); likewise
// fl_q(x^ - e) <= x. Converting a binary128
// y to double rounds to nearest (RN_d(y) is within half a spacing of y), so
// next_down(RN_d(y)) <= y <= next_up(RN_d(y)), also across a binade
// boundary (the spacing below 2^k is half the spacing above). Hence
// [next_down(RN_d(fl_q(x^ - e))), next_up(RN_d(fl_q(x^ + e)))] holds x.
// (In detail, for B with e = fl_q(24 u_q M^) >= 23.9 u_q M^: x^ + e - x >=
// e - 11 u_q M^, and the rounding of x^ + e is at most u_q (M^ + e), which
// that exceeds since e (1 - u_q) >= 12 u_q M^; A and disc likewise, with
// |disc^| <= (1 + 4 u_q) X^.)
// Signs: M^ == 0 is an exact zero (as in stage 1), |x^| > e/2 decides.

inline Iv iv_of_quad(Quad x, Quad e) {
  return {next_down(static_cast<double>(x - e)), next_up(static_cast<double>(x + e))};
}

inline CoeffEnclosure tight_coeffs(const float* q, const core::Ray& ray) {
  const Stage1<Quad> s = stage1<Quad>(q, ray);
  const Quad uq = static_cast<Quad>(0x1p-113);
  const Quad eA = 16 * uq * s.MA, eB = 24 * uq * s.MB, eC = 24 * uq * s.MC, eD = 56 * uq * s.X;
  CoeffEnclosure t;
  t.sa = sign_with_bound<Quad>(s.A, eA / 2, s.MA);
  t.sb = sign_with_bound<Quad>(s.B, eB / 2, s.MB);
  t.sc = sign_with_bound<Quad>(s.C, eC / 2, s.MC);
  // disc == 0 is certain only when B = C = 0 exactly (as in stage 1).
  t.sd = s.MB == 0 && s.MC == 0 ? 0 : sign_with_bound<Quad>(s.D, eD / 2, 1);
  t.A = s.MA == 0 ? Iv{0.0, 0.0} : iv_of_quad(s.A, eA);
  t.B = s.MB == 0 ? Iv{0.0, 0.0} : iv_of_quad(s.B, eB);
  t.C = s.MC == 0 ? Iv{0.0, 0.0} : iv_of_quad(s.C, eC);
  t.D = s.MB == 0 && s.MC == 0 ? Iv{0.0, 0.0} : iv_of_quad(s.D, eD);
  t.bpos = s.B >= 0;
  return t;
}


// ---- Exactly, in expansions of doubles or of binary128 -----------------------
//
// Every term of A, B and C (distributing b (px dy + dx py) and the like) is a
// product of at most three floats and a power of two: at most 72 significant
// bits, exact in binary128; in double, the product of the first two factors
// is exact (48 bits) and the third is Dekker's product of it (below): two
// doubles. Their exact sum is kept as a nonoverlapping expansion (Shewchuk's
// Grow-Expansion: Knuth's TwoSum, s = fl(a + b), bb = s - a,
// e = (a - (s - bb)) + (b - bb), gives a + b = s + e exactly under
// round-to-nearest without overflow; zero components dropped), whose sign is
// its largest component's. disc = B B - 4 A C is then the exact sum of
// Dekker's products of the components (Veltkamp's split with 2^ceil(p/2) + 1,
// 2^27 + 1 in double, 2^57 + 1 in binary128: a b = p + e exactly in radix 2
// without underflow or overflow), again an expansion.
// No underflow: every term is a multiple of 2^-448 (three factors of at
// least 2^-149 each, or fewer and coarser), and sums, TwoSum errors and
// Dekker's split parts of multiples of 2^k are multiples of 2^k; so every
// component of A, B, C is a nonzero multiple of 2^-448 and every product of
// two of them, with its Dekker error, a multiple of 2^-896, above double's
// least normal 2^-1022 and far above binary128's 2^-16382 (Dekker's product
// needs no underflow in its partial products, which are such multiples too).
// No overflow: magnitudes stay below 2^800, and the splits multiply by at
// most 2^57 + 1. So the signs of A, B, C and disc, zero included, are exact
// for every finite input; the values are enclosed by the outward double sums
// of their components. Used where both tiers' bounds fail (tangent rays: disc
// exactly 0, a double root; discs below the binary128 bound; kernel floats
// that may equal the exact value), before GMP: doubles first (hardware
// arithmetic, each about ten times cheaper than libgcc's soft binary128),
// binary128 where the double expansions would not fit their storage.
template <typename T, int N>
struct ExpansionOf {
  using Value = T;
  static constexpr int kCap = N;
  T c[N];  // nonoverlapping, increasing magnitude; at most one per term added
  int m = 0;
  // The caller keeps m + (terms added) <= N. Zero components are dropped
  // without a branch (stored, then not counted): whether a TwoSum error is
  // zero is data, and a branch on it mispredicts.
  void add(T v) {
    int k = 0;
    for (int i = 0; i < m; ++i) {
      const T a = v, b = c[i], sum = a + b, bv = sum - a, err = (a - (sum - bv)) + (b - bv);
      v = sum;
      c[k] = err;
      k += err != 0;
    }
    c[k] = v;
    k += v != 0;
    m = k;
  }
  // The same value in as few components as it takes: Shewchuk's Compress
  // ("Adaptive Precision Floating-Point Arithmetic and Fast Robust
  // Geometric Predicates", 1997, section 2.8): a pass from the largest
  // component down, then one back up, each step a Fast-Two-Sum (exact for
  // nonoverlapping components in round-to-nearest). Adding terms keeps one
  // component per term that left an error, often more than the exact value
  // needs, and disc's pairwise products of B's components are what
  // overflowed the storage (docs/fuzzing.md, "Throughput per CPU second").
  void compress() {
    if (m < 2) return;
    T g[N];
    int bottom = m - 1;
    T q = c[m - 1];
    for (int i = m - 2; i >= 0; --i) {
      const T sum = q + c[i], err = c[i] - (sum - q);
      if (err != 0) {
        g[bottom--] = sum;
        q = err;
      } else {
        q = sum;
      }
    }
    g[bottom] = q;
    int top = 0;
    for (int i = bottom + 1; i < m; ++i) {
      const T sum = g[i] + q, err = q - (sum - g[i]);
      if (err != 0) c[top++] = err;
      q = sum;
    }
    c[top] = q;
    m = top + (q != 0);
  }
  // A copy of the components in use (a plain copy moves the whole array).
  void assign(const ExpansionOf& o) {
    m = o.m;
    for (int k = 0; k < m; ++k) c[k] = o.c[k];
  }
  int sign() const { return m == 0 ? 0 : (c[m - 1] > 0 ? 1 : -1); }
  Iv enclosure() const {
    Iv r{0.0, 0.0};
    for (int k = 0; k < m; ++k) {
      const double d = static_cast<double>(c[k]);
      r = iv_add(r, static_cast<T>(d) == c[k] ? Iv{d, d} : Iv{next_down(d), next_up(d)});
    }
    return r;
  }
};
using Expansion = ExpansionOf<Quad, 40>;     // binary128
using ExpansionD = ExpansionOf<double, 64>;  // double

// Dekker's product: a b = *p + *e exactly (Veltkamp's split, above).
template <typename T>
inline void two_prod(T a, T b, T* p, T* e) {
  const T k = std::is_same_v<T, double> ? static_cast<T>(0x1p27 + 1) : static_cast<T>(0x1p57) + 1;
  const T ca = k * a, ah = ca - (ca - a), al = a - ah;
  const T cb = k * b, bh = cb - (cb - b), bl = b - bh;
  *p = a * b;
  *e = (((ah * bh - *p) + ah * bl) + al * bh) + al * bl;
}

// x += a b c for floats (as T) a, b, c: one exact product in binary128; in
// double a b is exact and (a b) c is Dekker's product, two components.
template <typename E>
inline void add_product3(E& x, typename E::Value a, typename E::Value b, typename E::Value c) {
  using T = typename E::Value;
  if constexpr (std::is_same_v<T, double>) {
    T p, e;
    two_prod(a * b, c, &p, &e);
    x.add(p);
    x.add(e);
  } else {
    x.add(a * b * c);
  }
}

// The exact A, B and C as expansions of their terms (above): A at most 12
// components in double (6 in binary128), B 21 (12), C 16 (10).
template <typename E>
struct TermsOf {
  using T = typename E::Value;
  T a, b, c, d, e, f, g, h, i, j, px, py, pz, dx, dy, dz;
  TermsOf(const float* q, const core::Ray& ray) {
    using namespace core::layout;
    a = q[kA], b = q[kB], c = q[kC], d = q[kD], e = q[kE], f = q[kF], g = q[kG], h = q[kH], i = q[kI], j = q[kJ];
    px = ray.origin[0], py = ray.origin[1], pz = ray.origin[2];
    dx = ray.direction[0], dy = ray.direction[1], dz = ray.direction[2];
  }
  void A(E& x) const {
    const T two = 2;
    add_product3(x, a, dx, dx), add_product3(x, two * b, dx, dy), add_product3(x, two * c, dx, dz);
    add_product3(x, e, dy, dy), add_product3(x, two * f, dy, dz), add_product3(x, h, dz, dz);
  }
  // B = 2 (a px dx + b (px dy + dx py) + c (px dz + dx pz) + d dx + e py dy
  //        + f (py dz + dy pz) + g dy + h pz dz + i dz)
  void B(E& x) const {
    const T two = 2;
    add_product3(x, two * a, px, dx), add_product3(x, two * b, px, dy), add_product3(x, two * b, dx, py);
    add_product3(x, two * c, px, dz), add_product3(x, two * c, dx, pz), x.add(two * d * dx);
    add_product3(x, two * e, py, dy), add_product3(x, two * f, py, dz), add_product3(x, two * f, dy, pz);
    x.add(two * g * dy), add_product3(x, two * h, pz, dz), x.add(two * i * dz);
  }
  void C(E& x) const {
    const T two = 2;
    add_product3(x, a, px, px), add_product3(x, two * b, px, py), add_product3(x, two * c, px, pz);
    x.add(two * d * px), add_product3(x, e, py, py), add_product3(x, two * f, py, pz);
    x.add(two * g * py), add_product3(x, h, pz, pz), x.add(two * i * pz), x.add(j);
  }
};
template <typename E>
inline void abc_expansions(const float* q, const core::Ray& ray, E& A, E& B, E& C) {
  const TermsOf<E> t(q, ray);
  t.A(A), t.B(B), t.C(C);
  A.compress(), B.compress(), C.compress();
}

// disc = B B - 4 A C from the expansions of A, B and C. Its terms are added
// a row at a time (B_x times B_x .. B_m, then A_x times C), and D is
// compressed when the next row would not fit its storage; false when even
// then it would not (the compressed partial sum and one row exceed it).
// (B_x B_y and B_y B_x are one term 2 B_x B_y: the factor 2 is exact.)
// Before the compression between rows, the whole 2 (m_B^2 + m_A m_C) terms
// had to fit at once, and discs of six-component B fell to binary128.
template <typename E>
inline bool disc_expansion(const E& A, const E& B, const E& C, E& D) {
  auto room = [&D](int terms) {
    if (D.m + terms <= E::kCap) return true;
    D.compress();
    return D.m + terms <= E::kCap;
  };
  typename E::Value p, r;
  for (int x = 0; x < B.m; ++x) {
    if (!room(2 * (B.m - x))) return false;
    two_prod(B.c[x], B.c[x], &p, &r), D.add(p), D.add(r);
    for (int y = x + 1; y < B.m; ++y) two_prod(2 * B.c[x], B.c[y], &p, &r), D.add(p), D.add(r);
  }
  for (int x = 0; x < A.m; ++x) {
    if (!room(2 * C.m)) return false;
    for (int y = 0; y < C.m; ++y) two_prod(-4 * A.c[x], C.c[y], &p, &r), D.add(p), D.add(r);  // -4 a exact
  }
  return true;
}

// The exact A, B, C and disc as expansions, each compressed. False when
// disc would not fit the expansion's storage (disc_expansion; the caller
// falls back to the next tier).
// (B first: a B of more than kCap / 2 components cannot make a row of disc,
// and the rest is not computed.)
template <typename E>
inline bool coeff_expansions(const float* q, const core::Ray& ray, E& A, E& B, E& C, E& D) {
  const TermsOf<E> t(q, ray);
  t.B(B);
  B.compress();
  if (2 * B.m > E::kCap) return false;
  t.A(A), t.C(C);
  A.compress(), C.compress();
  if (2 * C.m > E::kCap || !disc_expansion(A, B, C, D)) return false;
  D.compress();
  return true;
}

// The exact signs and enclosures of A, B, C and disc (above); false as
// coeff_expansions.
template <typename E>
inline bool exact_coeffs_in(const float* q, const core::Ray& ray, CoeffEnclosure* out) {
  E A, B, C, D;
  if (!coeff_expansions(q, ray, A, B, C, D)) return false;
  CoeffEnclosure res;
  res.sa = A.sign(), res.sb = B.sign(), res.sc = C.sign(), res.sd = D.sign();
  res.A = A.enclosure(), res.B = B.enclosure(), res.C = C.enclosure(), res.D = D.enclosure();
  res.bpos = res.sb >= 0;
  res.disc_exact = true;
  *out = res;
  return true;
}
// Doubles first, binary128 where they do not fit.
inline bool exact_coeffs_q(const float* q, const core::Ray& ray, CoeffEnclosure* out) {
  return exact_coeffs_in<ExpansionD>(q, ray, out) || exact_coeffs_in<Expansion>(q, ray, out);
}

// The tier after stage 1: the exact expansions in double where they fit
// (short operands: the degenerate quadrics and special rays whose exact
// zeros stage 1 cannot tell; exact signs, enclosures of a few ulps, in
// hardware arithmetic), else stage 1 in binary128 (tight_coeffs: long
// operands, near-zero discs of grazing rays). Counters::*_tight count what
// either decided.
inline CoeffEnclosure second_tier(const float* q, const core::Ray& ray) {
  CoeffEnclosure c;
  if (exact_coeffs_in<ExpansionD>(q, ray, &c)) return c;
  return tight_coeffs(q, ray);
}

// Whether the float k is exactly a root of the exact A t^2 + B t + C: the
// sign of A k^2 + B k + C from the binary128 expansions of A, B, C,
// each component times k by Dekker's products, summed as an expansion.
// Returns 1 (k is a root), 0 (it is not), -1 (does not fit the storage).
inline int root_is_float(const float* q, const core::Ray& ray, float kf) {
  Expansion A, B, F;
  abc_expansions(q, ray, A, B, F);  // F starts as C
  if (F.m + 4 * A.m + 2 * B.m > 40) return -1;
  const Quad k = kf;
  Quad p, r, p2, r2;
  for (int x = 0; x < B.m; ++x) two_prod(B.c[x], k, &p, &r), F.add(p), F.add(r);
  for (int x = 0; x < A.m; ++x) {
    two_prod(A.c[x], k, &p, &r);
    two_prod(p, k, &p2, &r2), F.add(p2), F.add(r2);
    two_prod(r, k, &p2, &r2), F.add(p2), F.add(r2);
  }
  return F.m == 0 ? 1 : 0;
}

// The exact hit for an enclosure t of the exact root: the point p = o + t d,
// the half gradient n = rows (p, 1) (the kernel's matrix rows,
// core::layout::kGradientRows) and |n|^2, from the unflushed input words.
struct HitEnclosure {
  Iv p[3], n[3], norm2;
};
// When t is the point of a float value (an exactly known root, see
// root_is_float), t d_k is exact in double (24 + 24 bits) and o_k + t d_k is
// a point when TwoSum finds no error.
inline HitEnclosure enclose_hit(const float* q, const core::Ray& ray, const Iv& t) {
  HitEnclosure h;
  const bool float_point = t.lo == t.hi && std::fabs(t.lo) <= std::numeric_limits<float>::max() &&
                           static_cast<double>(static_cast<float>(t.lo)) == t.lo;
  for (std::size_t k = 0; k < 3; ++k) {
    if (float_point) {
      const double a = ray.origin[k], b = t.lo * ray.direction[k], sum = a + b, bv = sum - a;
      if ((a - (sum - bv)) + (b - bv) == 0) {
        h.p[k] = iv_point(sum);
        continue;
      }
    }
    h.p[k] = iv_add(iv_point(ray.origin[k]), iv_scale(t, ray.direction[k]));
  }
  for (std::size_t r = 0; r < 3; ++r) {
    Iv acc = iv_point(q[core::layout::kGradientRows[r][3]]);
    for (std::size_t k = 0; k < 3; ++k) acc = iv_add(acc, iv_scale(h.p[k], q[core::layout::kGradientRows[r][k]]));
    h.n[r] = acc;
  }
  h.norm2 = iv_add(iv_add(iv_sqr(h.n[0]), iv_sqr(h.n[1])), iv_sqr(h.n[2]));
  return h;
}

}  // namespace quadcheck::oracle::detail
