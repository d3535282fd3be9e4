// quadcheck core: the certified skip bounds, proofs that a batch may leave a
// quadric out for a ray without changing a word (docs/core-model.md,
// "Skipping"): skip_bound, before computing, that the kernel's float
// computation takes the `disc < 0` (or `A == 0`) `continue` branch; and
// cannot_beat (at the end of this file), once A, B and disc are known, that
// neither root can beat the ray's current nearest t.
//
// For one quadric and one ray origin p (a camera image: every ray shares
// it), the kernel's C is a float c known exactly (computed once by
// core::quadratic, batch.cpp's hoisting). In real arithmetic on the (loaded)
// float inputs, with M the symmetric matrix (a b c; b e f; c f h), m = (d, g,
// i) and gv = M p + m,
//   A* = d^T M d,  B* = 2 gv.d,  D(d) = B*^2 - 4 A* c = 4 d^T N d,
//   N = gv gv^T - c M,
// a quadratic form in the direction d. The kernel's floats A, B and disc
// differ from A*, B* and D by rounding only: with u = 2^-24, eta = 2^-125 the
// absolute error one operation may add by underflow (2^-150 under IEEE, a
// flush below 2^-126 under FTZ), h = |M| |p| + |m| and the kernel's order of
// operations (core::quadratic: each term's products left to right, then the
// terms' sum left to right; 2*b, 2*s and 4*A are exact scalings),
//   |A - A*| <= gamma_7 |d|^T |M| |d| + eta_A,     gamma_k = k u / (1 - k u)
//   |B - B*| <= gamma_11 2 h.|d| + eta_B,
//   disc <= D + 4 (24.1 u |h|^2 + 9.1 u |c| |M|_F) |d|^2 + E_abs,
// as long as nothing overflows (dsafe below: every |d_k| <= dsafe keeps each
// intermediate of the kernel and of the test under 2^125). So
//   d^T (N + sigma I) d < -tau,  sigma >= 2^-18 (|h|^2 + |c| |M|_F), tau >= E_abs / 4
// proves disc < 0 in floats. The test itself is evaluated in float (six
// products d_i d_j once per ray, then six products and five sums per
// quadric, summed in a tree): its rounding (at most gamma_7 on the sum of
// its terms' magnitudes) and
// the rounding of the form's coefficients to float are covered by a further
// 2^-18 |N|_F in sigma, its underflow by a further term in tau. The form's
// coefficients and tau are computed in double, with a margin of 1.01 on
// every bound (a double operation rounds by 2^-53, a few thousand times less).
//
// Where the bound would be unsound, it is switched off (dsafe = -1, which no
// direction satisfies): a NaN or infinite coefficient, origin word or c; a
// scene so large that the kernel could overflow at every direction. A NaN or
// infinite direction fails `|d_k| <= dsafe`. Subnormals need no special case:
// eta covers both gradual underflow and FTZ's flush.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "quadcheck/core/layout.hpp"

namespace quadcheck::core {

// The skip test for one quadric and one origin: skip the ray with direction
// d (every |d_k| <= dsafe) when skip_form(d) < neg_tau.
struct SkipBound {
  // Coefficients of d_x^2, d_y^2, d_z^2, d_x d_y, d_x d_z, d_y d_z.
  std::array<float, 6> form{};
  float neg_tau = 0;    // -tau, rounded away from zero
  float dsafe = -1;     // the largest |d_k| for which the bound holds; -1: never skip
};

#include "quadcheck/core/skip_tests.inc"  // skip_products, skip_form, cannot_beat

namespace skip_detail {
inline bool finite(double x) { return std::isfinite(x); }
// An e with y < 2^(e-1) for y > 0 finite (a factor 2 to spare for the
// rounding of y's own computation), from the exponent field.
inline int log2_above(double y) {
  const auto field = static_cast<int>((std::bit_cast<std::uint64_t>(y) >> 52) & 0x7FF);
  return (field == 0 ? -1022 : field - 1023) + 2;
}
inline double pow2(int k) {  // 2^k, k in [-1022, 1023]
  return std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
}
// A power of two at most 2^L / y, and one at most sqrt(2^L / y), clamped to [2^-100, 2^20].
inline int clamp_exp(int k) { return k < -100 ? -100 : k > 20 ? 20 : k; }
inline double pow2_below(int L, double y) { return pow2(clamp_exp(L - log2_above(y))); }
inline double pow2_below_sqrt(int L, double y) {
  const int k = L - log2_above(y);
  return pow2(clamp_exp(k >= 0 ? k / 2 : -((-k + 1) / 2)));
}
// x >= 0 as a float not above it (0 if none), x below 2^120.
inline float float_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) - 1);
  return f;
}
// x >= 0 as a float not below it, x below 2^120.
inline float float_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1);
  return f;
}
// max and min of values known not to be NaN (no libm call).
inline double mx(double x, double y) { return x > y ? x : y; }
inline double mn(double x, double y) { return x < y ? x : y; }
}  // namespace skip_detail

// `q`: the quadric's ten coefficients as the kernel's operations see them
// (loaded: flushed under FTZ); `p`: the origin, loaded; `c`: the kernel's C
// for that origin (core::quadratic under the profile's arithmetic).
inline SkipBound skip_bound(const float* q, const std::array<float, 3>& p, float c) {
  using namespace layout;
  using skip_detail::finite;
  using skip_detail::mn;
  using skip_detail::mx;
  SkipBound out;
  if (!finite(c)) return out;
  for (std::size_t k = 0; k < kCoeffsPerQuad; ++k)
    if (!finite(q[k])) return out;
  for (float x : p)
    if (!finite(x)) return out;
  const double a = q[kA], b = q[kB], cc = q[kC], d = q[kD], e = q[kE], f = q[kF], g = q[kG], h = q[kH],
               i = q[kI];
  const double px = p[0], py = p[1], pz = p[2], C = c;
  const double M[3][3] = {{a, b, cc}, {b, e, f}, {cc, f, h}};
  const double lin[3] = {d, g, i}, pv[3] = {px, py, pz};
  double gv[3], hv[3], hs = 0, h2 = 0, K = 0, P = 0;
  for (std::size_t r = 0; r < 3; ++r) {
    gv[r] = lin[r];
    hv[r] = std::fabs(lin[r]);
    for (std::size_t k = 0; k < 3; ++k) {
      gv[r] += M[r][k] * pv[k];
      hv[r] += std::fabs(M[r][k]) * std::fabs(pv[k]);
    }
    hs += hv[r];
    h2 += hv[r] * hv[r];
    P = mx(P, std::fabs(pv[r]));
  }
  for (std::size_t k = 0; k < kCoeffsPerQuad; ++k) K = mx(K, std::fabs(static_cast<double>(q[k])));
  const double absC = std::fabs(C);
  // N = gv gv^T - c M: six entries (symmetric).
  const double n00 = gv[0] * gv[0] - C * a, n11 = gv[1] * gv[1] - C * e, n22 = gv[2] * gv[2] - C * h;
  const double n01 = gv[0] * gv[1] - C * b, n02 = gv[0] * gv[2] - C * cc, n12 = gv[1] * gv[2] - C * f;
  // Upper bounds of the Frobenius norms (no sqrt: the entries' L1 norm is above it).
  const double mf = std::fabs(a) + std::fabs(e) + std::fabs(h) + 2 * (std::fabs(b) + std::fabs(cc) + std::fabs(f));
  const double nf = std::fabs(n00) + std::fabs(n11) + std::fabs(n22) +
                    2 * (std::fabs(n01) + std::fabs(n02) + std::fabs(n12));
  const double k18 = 0x1p-18;
  const double sigma1 = k18 * (h2 + absC * mf);
  const double sigma = 1.01 * (1.001 * sigma1 + k18 * nf);
  const double n[6] = {n00 + sigma, n11 + sigma, n22 + sigma, 2 * n01, 2 * n02, 2 * n12};
  double nmax = 0, nsum = 0;
  for (double x : n) {
    nmax = mx(nmax, std::fabs(x));
    nsum += std::fabs(x);
  }
  if (!finite(nsum) || nmax > 0x1p100 || K > 0x1p120) return out;

  // dsafe, a power of two: every intermediate of A, B, disc (kernel) and of
  // the test stays under 2^125.
  using skip_detail::pow2_below;
  using skip_detail::pow2_below_sqrt;
  double ds = 0x1p20;
  if (K > 0) ds = mn(ds, pow2_below_sqrt(124, 36 * K));  // a*dx*dx, the sums of A, 4*A
  if (hs > 0) ds = mn(ds, pow2_below(60, 1.01 * hs));    // B's products and sums; B*B <= 2^122
  if (K > 0 && absC > 0) ds = mn(ds, pow2_below_sqrt(122, 9 * K * absC));  // 4*A*C
  if (P > 0) ds = mn(ds, pow2_below(122, P));            // px*dy, px*dy + dx*py
  if (nmax > 0) ds = mn(ds, pow2_below_sqrt(118, nmax)); // the test's terms
  if (!(ds > 0x1p-60)) return out;

  // tau: underflow of the kernel's operations (E_abs / 4) and of the test.
  const double eta = 0x1p-125;
  const double eta_a = 1.01 * eta * (6 * ds + 11);
  const double eta_b = 2.02 * eta * (3 * ds + 9 * K + 17);
  const double sb_max = 2.02 * ds * hs;
  const double e_abs = 2.1 * eta_b * (sb_max + eta_b) + 4.1 * absC * eta_a + 3 * eta;
  const double tau_test = 1.01 * (eta * (11 + nsum) + 6 * 0x1p-149 * ds * ds);
  const double tau = 1.01 * (e_abs / 4 + tau_test);
  if (!finite(tau) || tau > 0x1p100) return out;

  for (std::size_t k = 0; k < 6; ++k) out.form[k] = static_cast<float>(n[k]);
  out.neg_tau = -skip_detail::float_up(tau);
  out.dsafe = skip_detail::float_down(ds);
  return out;
}

// skip_tests.inc's operations on one float, as the batch core's LaneOps on
// lanes: plain IEEE (their error is part of the bounds), and bit steps.
struct SkipScalarOps {
  static float mul(float x, float y) { return x * y; }
  static float add(float x, float y) { return x + y; }
  static float sub(float x, float y) { return x - y; }
  static float abs(float x) { return std::fabs(x); }
  static float neg(float x) { return -x; }
  static float flip_sign(float x, float s) { return std::signbit(s) ? -x : x; }
  static float next_up(float x) { return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) + 1u); }
  static float next_down(float x) { return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) - 1u); }
  static bool le(float x, float y) { return x <= y; }
  static bool gt_zero(float x) { return x > 0.0F; }
  static bool lt_inf(float x) { return x < std::numeric_limits<float>::infinity(); }
  static bool both(bool x, bool y) { return x && y; }
};

// The test on one float direction, as the batch core runs it on lanes.
inline bool skip_certified(const SkipBound& s, const std::array<float, 3>& dir) {
  for (float x : dir)
    if (!(std::fabs(x) <= s.dsafe)) return false;
  const auto dd = skip_products<SkipScalarOps>(dir[0], dir[1], dir[2]);
  return skip_form<SkipScalarOps>(s.form, dd) < s.neg_tau;
}

// For one quadric and lane, in floats: true only if the kernel's
// t_finals[x] from these two_a, B and disc is 0 or >= `best` (a positive
// float), so that the scan cannot take it; without FTZ, only if neither
// root is below `best`.
inline bool cannot_beat_scalar(float two_a, float b, float disc, float best) {
  return cannot_beat<SkipScalarOps>(two_a, b, disc, best);
}

}  // namespace quadcheck::core
