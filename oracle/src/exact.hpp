// quadcheck oracle, internal: exact dyadic arithmetic, exact signs of
// p + q*sqrt(D), and correct rounding of such numbers to float.
//
// Representation (docs/oracle.md, "Representation"). Every finite binary32
// value is m * 2^e with m an integer, |m| < 2^24, e in [-149, 104]. A Dy holds
// an integer M (GMP, through Boost.Multiprecision's mpz_int) and an exponent
// E: the value M * 2^E. Sums and products of Dys are Dys, computed without
// rounding (a sum aligns both to the smaller exponent), so A, B, C and
// disc = B^2 - 4AC, as the paper's formulas define them at the float inputs,
// are held exactly for every finite input, subnormals and the largest finite
// values included. Sizes stay bounded: |A|, |B|, |C| < 2^391 and their lowest
// bit is >= 2^-447, so their M need at most 838 bits; disc (< 2^783, lowest bit >= 2^-894) at most 1678.
// Roots and everything derived from them are p + q*sqrt(disc) over a positive
// dyadic denominator: exact comparisons need only signs of such forms.
#pragma once

#include <cstdint>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#endif
#include <boost/multiprecision/gmp.hpp>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#include <mpfr.h>

#include "quadcheck/core/kernel.hpp"

namespace quadcheck::oracle::detail {

using Int = boost::multiprecision::mpz_int;

// M * 2^E, exact. M == 0 means zero (E then irrelevant).
struct Dy {
  Int m;
  long e = 0;
};

Dy dy_from_int(long v);
Dy dy_from_float(float x);    // x finite
Dy dy_from_double(double x);  // x finite
Dy dy_pow2(long k, int sign = 1);  // sign * 2^k

Dy operator+(const Dy& a, const Dy& b);
Dy operator-(const Dy& a, const Dy& b);
Dy operator*(const Dy& a, const Dy& b);
Dy operator-(const Dy& a);
Dy scaled(const Dy& a, long k);  // a * 2^k
int sign(const Dy& a);
bool is_zero(const Dy& a);
int cmp(const Dy& a, const Dy& b);  // sign(a - b)
double to_double(const Dy& a);      // nearest double (no overflow for our magnitudes)

// sign(p + q*sqrt(d)), d >= 0.
int sign_surd(const Dy& p, const Dy& q, const Dy& d);
// sign(a + b*sqrt(d1) + c*sqrt(d2)), d1, d2 >= 0.
int sign_surd2(const Dy& a, const Dy& b, const Dy& d1, const Dy& c, const Dy& d2);

// A number (p + q*sqrt(d)) / r with r > 0; d points at the quadric's disc.
struct Surd {
  Dy p, q, r;
  const Dy* d = nullptr;
};
int sign(const Surd& s);
int cmp(const Surd& s, const Dy& k);     // sign(s - k)
int cmp(const Surd& x, const Surd& y);   // sign(x - y), any discs
Surd mul(const Surd& x, const Surd& y);  // same disc

// ---- The exact quadric ---------------------------------------------------

struct ExactQuad {
  Dy A, B, C, D;  // the paper's A, B, C and disc = B^2 - 4AC at the float inputs
};
ExactQuad exact_quad(const float* q, const core::Ray& ray);

// The exact hit point o + t d of a root t = (t.p + t.q sqrt D) / t.r, and the
// half gradient there over the same denominator: n_r = (np[r] + nq[r] sqrt D) / t.r,
// and |n|^2 = n2 = (N0 + N1 sqrt D) / t.r^2.
struct ExactHit {
  Surd point[3];
  Dy np[3], nq[3];
  Surd n2;
};
ExactHit exact_hit(const float* q, const core::Ray& ray, const Surd& t);

// Reference (a)'s normal at that hit: the half gradient times the kernel's
// inverse square root of the float nearest the exact |n|^2 (under the
// profile's read), its Newton step y0 (3/2 - |n|^2/2 y0^2) done exactly.
// `mid` (may be null) is set when rounding |n|^2 needed an exact midpoint test.
void exact_kernel_normal(const ExactHit& h, const Surd& t, const core::Profile& prof, Surd (&normal)[3],
                         bool* mid);

// ---- MPFR evaluation and correct rounding -------------------------------

// Working precision of every approximation. The relative error of each
// approximation below is at most 2^-kApproxBits (proofs at the definitions).
inline constexpr long kPrec = 256;
inline constexpr long kApproxBits = kPrec - 8;

struct Mp {
  mpfr_t v;
  explicit Mp(long prec = kPrec) { mpfr_init2(v, prec); }
  ~Mp() { mpfr_clear(v); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
};

// y := the exact value of x (precision raised to fit).
void set_exact(mpfr_t y, const Dy& x);
// y ~ (p + q sqrt d)/r with relative error <= 2^-kApproxBits; returns false
// when the value is exactly zero (y is then set to +0).
bool approx(mpfr_t y, const Surd& s);

// Correctly rounded float of a nonzero real x, given y ~ x with relative
// error <= 2^-kApproxBits and an exact oracle sign_minus(m) = sign(x - m)
// for dyadic m. `midpoint_used` is set when the exact test was needed.
template <typename SignMinus>
float round_to_float(const mpfr_t y, SignMinus&& sign_minus, bool* midpoint_used);

// Correctly rounded float of a Surd (exact zero -> +0).
float round_surd(const Surd& s, double* approx_out, bool* midpoint_used);

// The float midpoint between adjacent floats lo < hi as a Dy (an infinity
// stands for 2^128, so FLT_MAX|inf gives the overflow threshold).
Dy float_midpoint(float lo, float hi);

// Implementation of round_to_float (template).
float pick_rounding(float lo, float hi, int s);  // s = sign(x - midpoint(lo, hi))
bool float_bracket(const mpfr_t y, float* lo, float* hi);  // true when lo == hi

template <typename SignMinus>
float round_to_float(const mpfr_t y, SignMinus&& sign_minus, bool* midpoint_used) {
  float lo, hi;
  if (float_bracket(y, &lo, &hi)) return lo;
  if (midpoint_used) *midpoint_used = true;
  return pick_rounding(lo, hi, sign_minus(float_midpoint(lo, hi)));
}

}  // namespace quadcheck::oracle::detail
