// quadcheck oracle, internal: exact arithmetic (see exact.hpp).
#include "exact.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace quadcheck::oracle::detail {

namespace {

mpz_ptr raw(Int& x) { return x.backend().data(); }
mpz_srcptr raw(const Int& x) { return x.backend().data(); }

// Strips trailing zero bits of M into E, so equal values have equal forms and
// the integers stay as short as the value allows.
void normalize(Dy& x) {
  mpz_ptr p = raw(x.m);
  if (mpz_sgn(p) == 0) {
    x.e = 0;
    return;
  }
  const mp_bitcnt_t tz = mpz_scan1(p, 0);
  if (tz > 0) {
    mpz_tdiv_q_2exp(p, p, tz);
    x.e += static_cast<long>(tz);
  }
}

Dy make(std::uint64_t mag, bool negative, long e) {
  Dy r;
  if (mag == 0) return r;
  const int tz = std::countr_zero(mag);
  mag >>= tz;
  r.m = Int(static_cast<unsigned long long>(mag));
  if (negative) r.m = -r.m;
  r.e = e + tz;
  return r;
}

}  // namespace

Dy dy_from_int(long v) {
  const bool neg = v < 0;
  const std::uint64_t mag = neg ? static_cast<std::uint64_t>(-(v + 1)) + 1u : static_cast<std::uint64_t>(v);
  return make(mag, neg, 0);
}

Dy dy_from_float(float x) {
  const std::uint32_t u = std::bit_cast<std::uint32_t>(x);
  const std::uint32_t ex = (u >> 23) & 0xFFu;
  std::uint32_t frac = u & 0x7FFFFFu;
  if (ex == 0xFFu) throw std::logic_error("dy_from_float: non-finite");
  long e = -149;
  if (ex != 0) {
    frac |= 0x800000u;
    e = static_cast<long>(ex) - 150;
  }
  return make(frac, (u >> 31) != 0, e);
}

Dy dy_from_double(double x) {
  const std::uint64_t u = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t ex = (u >> 52) & 0x7FFu;
  std::uint64_t frac = u & ((std::uint64_t{1} << 52) - 1);
  if (ex == 0x7FFu) throw std::logic_error("dy_from_double: non-finite");
  long e = -1074;
  if (ex != 0) {
    frac |= std::uint64_t{1} << 52;
    e = static_cast<long>(ex) - 1075;
  }
  return make(frac, (u >> 63) != 0, e);
}

Dy dy_pow2(long k, int sgn) { return make(1, sgn < 0, k); }

Dy operator+(const Dy& a, const Dy& b) {
  if (mpz_sgn(raw(a.m)) == 0) return b;
  if (mpz_sgn(raw(b.m)) == 0) return a;
  Dy r;
  const Dy& lo = a.e <= b.e ? a : b;  // the one with the smaller exponent
  const Dy& hi = a.e <= b.e ? b : a;
  r.e = lo.e;
  mpz_mul_2exp(raw(r.m), raw(hi.m), static_cast<mp_bitcnt_t>(hi.e - lo.e));
  mpz_add(raw(r.m), raw(r.m), raw(lo.m));
  normalize(r);
  return r;
}

Dy operator-(const Dy& a) {
  Dy r = a;
  mpz_neg(raw(r.m), raw(r.m));
  return r;
}

Dy operator-(const Dy& a, const Dy& b) { return a + (-b); }

Dy operator*(const Dy& a, const Dy& b) {
  Dy r;
  if (mpz_sgn(raw(a.m)) == 0 || mpz_sgn(raw(b.m)) == 0) return r;
  mpz_mul(raw(r.m), raw(a.m), raw(b.m));
  r.e = a.e + b.e;  // a product of odd integers is odd: already normal
  return r;
}

Dy scaled(const Dy& a, long k) {
  Dy r = a;
  if (mpz_sgn(raw(r.m)) != 0) r.e += k;
  return r;
}

int sign(const Dy& a) { return mpz_sgn(raw(a.m)); }
bool is_zero(const Dy& a) { return mpz_sgn(raw(a.m)) == 0; }
int cmp(const Dy& a, const Dy& b) { return sign(a - b); }

void set_exact(mpfr_t y, const Dy& x) {
  if (is_zero(x)) {
    mpfr_set_zero(y, 1);
    return;
  }
  const long bits = static_cast<long>(mpz_sizeinbase(raw(x.m), 2));
  mpfr_set_prec(y, std::max<long>(bits, MPFR_PREC_MIN));
  mpfr_set_z_2exp(y, raw(x.m), x.e, MPFR_RNDN);  // exact: precision >= bit length
}

double to_double(const Dy& a) {
  Mp y(64);
  set_exact(y.v, a);
  return mpfr_get_d(y.v, MPFR_RNDN);
}

int sign_surd(const Dy& p, const Dy& q, const Dy& d) {
  const int sp = sign(p);
  const int sq = is_zero(d) ? 0 : sign(q);
  if (sq == 0) return sp;
  if (sp == 0 || sp == sq) return sq;
  // Opposite signs: the larger magnitude wins; |p| vs |q| sqrt(d) by squares.
  const int c = sign(p * p - q * q * d);
  return c > 0 ? sp : (c < 0 ? sq : 0);
}

int sign_surd2(const Dy& a, const Dy& b, const Dy& d1, const Dy& c, const Dy& d2) {
  const int sx = sign_surd(a, b, d1);          // X = a + b sqrt(d1)
  const int sy = is_zero(d2) ? 0 : sign(c);    // Y = c sqrt(d2)
  if (sy == 0) return sx;
  if (sx == 0 || sx == sy) return sy;
  // |X| vs |Y|: X^2 - Y^2 = (a^2 + b^2 d1 - c^2 d2) + 2ab sqrt(d1).
  const int s = sign_surd(a * a + b * b * d1 - c * c * d2, scaled(a * b, 1), d1);
  return s > 0 ? sx : (s < 0 ? sy : 0);
}

int sign(const Surd& s) { return sign_surd(s.p, s.q, *s.d); }

int cmp(const Surd& s, const Dy& k) { return sign_surd(s.p - k * s.r, s.q, *s.d); }

int cmp(const Surd& x, const Surd& y) {
  // x - y = (x.p y.r - y.p x.r + x.q y.r sqrt(dx) - y.q x.r sqrt(dy)) / (x.r y.r)
  const Dy a = x.p * y.r - y.p * x.r;
  const Dy b = x.q * y.r;
  const Dy c = -(y.q * x.r);
  if (x.d == y.d || cmp(*x.d, *y.d) == 0) return sign_surd(a, b + c, *x.d);
  return sign_surd2(a, b, *x.d, c, *y.d);
}

Surd mul(const Surd& x, const Surd& y) {
  Surd r;
  r.d = x.d;
  r.p = x.p * y.p + x.q * y.q * *x.d;
  r.q = x.p * y.q + x.q * y.p;
  r.r = x.r * y.r;
  return r;
}

ExactQuad exact_quad(const float* q, const core::Ray& ray) {
  using namespace core::layout;
  const Dy a = dy_from_float(q[kA]), b = dy_from_float(q[kB]), c = dy_from_float(q[kC]);
  const Dy d = dy_from_float(q[kD]), e = dy_from_float(q[kE]), f = dy_from_float(q[kF]);
  const Dy g = dy_from_float(q[kG]), h = dy_from_float(q[kH]), i = dy_from_float(q[kI]);
  const Dy j = dy_from_float(q[kJ]);
  const Dy px = dy_from_float(ray.origin[0]), py = dy_from_float(ray.origin[1]);
  const Dy pz = dy_from_float(ray.origin[2]);
  const Dy dx = dy_from_float(ray.direction[0]), dy = dy_from_float(ray.direction[1]);
  const Dy dz = dy_from_float(ray.direction[2]);
  ExactQuad r;
  // A = a dx dx + 2b dx dy + 2c dx dz + e dy dy + 2f dy dz + h dz dz
  r.A = a * dx * dx + scaled(b * dx * dy + c * dx * dz + f * dy * dz, 1) + e * dy * dy + h * dz * dz;
  // B = 2 (a px dx + b (px dy + dx py) + c (px dz + dx pz) + d dx + e py dy
  //        + f (py dz + dy pz) + g dy + h pz dz + i dz)
  r.B = scaled(a * px * dx + b * (px * dy + dx * py) + c * (px * dz + dx * pz) + d * dx +
                   e * py * dy + f * (py * dz + dy * pz) + g * dy + h * pz * dz + i * dz,
               1);
  // C = a px px + 2b px py + 2c px pz + 2d px + e py py + 2f py pz + 2g py
  //   + h pz pz + 2i pz + j
  r.C = a * px * px + e * py * py + h * pz * pz +
        scaled(b * px * py + c * px * pz + d * px + f * py * pz + g * py + i * pz, 1) + j;
  r.D = r.B * r.B - scaled(r.A * r.C, 2);
  return r;
}

// ---- MPFR ------------------------------------------------------------------

bool approx(mpfr_t y, const Surd& s) {
  const Dy& d = *s.d;
  const int sp = sign(s.p);
  const int sq = is_zero(d) ? 0 : sign(s.q);
  if (sp == 0 && sq == 0) {
    mpfr_set_zero(y, 1);
    return false;
  }
  Mp P, R;
  set_exact(P.v, s.p);
  set_exact(R.v, s.r);
  if (sq == 0) {
    mpfr_div(y, P.v, R.v, MPFR_RNDN);  // one rounding: relative error <= 2^-kPrec
    return true;
  }
  Mp Q, D, w(kPrec);
  set_exact(Q.v, s.q);
  set_exact(D.v, d);
  mpfr_sqrt(w.v, D.v, MPFR_RNDN);
  mpfr_mul(w.v, w.v, Q.v, MPFR_RNDN);  // q sqrt(d) (1 + theta_2)
  if (sp == 0 || sp == sq) {
    // p and q sqrt(d) have the same sign: no cancellation, so
    // p + q sqrt(d)(1 + theta_2) = (p + q sqrt(d))(1 + theta'_2). Sum and
    // division add two roundings: relative error <= gamma_4 < 2^-(kPrec-3).
    mpfr_add(w.v, w.v, P.v, MPFR_RNDN);
    mpfr_div(y, w.v, R.v, MPFR_RNDN);
    return true;
  }
  // Opposite signs: (p + q sqrt d)/r = (p^2 - q^2 d) / (r (p - q sqrt d)); the
  // numerator is exact, p and -q sqrt(d) have the same sign: gamma_5.
  const Dy num = s.p * s.p - s.q * s.q * d;
  if (is_zero(num)) {
    mpfr_set_zero(y, 1);
    return false;
  }
  Mp N;
  set_exact(N.v, num);
  mpfr_sub(w.v, P.v, w.v, MPFR_RNDN);
  mpfr_mul(w.v, w.v, R.v, MPFR_RNDN);
  mpfr_div(y, N.v, w.v, MPFR_RNDN);
  return true;
}

Dy float_midpoint(float lo, float hi) {
  auto val = [](float x) {
    if (x != x) throw std::logic_error("float_midpoint: NaN");
    if ((std::bit_cast<std::uint32_t>(x) & 0x7FFFFFFFu) == 0x7F800000u)
      return dy_pow2(128, x < 0 ? -1 : 1);  // an infinity stands for 2^128
    return dy_from_float(x);
  };
  return scaled(val(lo) + val(hi), -1);
}

float pick_rounding(float lo, float hi, int s) {
  if (s < 0) return lo;
  if (s > 0) return hi;
  return (std::bit_cast<std::uint32_t>(lo) & 1u) == 0 ? lo : hi;  // tie: even
}

bool float_bracket(const mpfr_t y, float* lo, float* hi) {
  // |x - y| <= 2^-kApproxBits |x| implies |x - y| <= 2^(1-kApproxBits) |y|.
  Mp w(kPrec), a(kPrec + 8), b(kPrec + 8);
  mpfr_abs(w.v, y, MPFR_RNDN);
  mpfr_mul_2si(w.v, w.v, 1 - kApproxBits, MPFR_RNDN);  // exact
  mpfr_sub(a.v, y, w.v, MPFR_RNDD);
  mpfr_add(b.v, y, w.v, MPFR_RNDU);
  *lo = mpfr_get_flt(a.v, MPFR_RNDN);
  *hi = mpfr_get_flt(b.v, MPFR_RNDN);
  const std::uint32_t ul = std::bit_cast<std::uint32_t>(*lo), uh = std::bit_cast<std::uint32_t>(*hi);
  if (ul == uh) return true;
  // Rounding is monotone, so RN(x) is lo or hi; the enclosure is far narrower
  // than a float's spacing, so they must be neighbours.
  auto ord = [](std::uint32_t u) {
    return (u & 0x80000000u) ? -static_cast<std::int64_t>(u & 0x7FFFFFFFu) : static_cast<std::int64_t>(u);
  };
  if (ord(uh) - ord(ul) != 1) throw std::logic_error("float_bracket: enclosure wider than one float");
  return false;
}

float round_surd(const Surd& s, double* approx_out, bool* midpoint_used) {
  Mp y;
  if (!approx(y.v, s)) {
    if (approx_out) *approx_out = 0;
    return 0.0F;  // an exact zero is +0
  }
  if (approx_out) *approx_out = mpfr_get_d(y.v, MPFR_RNDN);
  return round_to_float(y.v, [&](const Dy& m) { return cmp(s, m); }, midpoint_used);
}

ExactHit exact_hit(const float* q, const core::Ray& ray, const Surd& t) {
  ExactHit h;
  for (std::size_t k = 0; k < 3; ++k) {
    const Dy o = dy_from_float(ray.origin[k]), d = dy_from_float(ray.direction[k]);
    h.point[k] = Surd{o * t.r + d * t.p, d * t.q, t.r, t.d};
  }
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& m = core::layout::kGradientRows[r];
    h.np[r] = dy_from_float(q[m[3]]) * t.r;
    for (std::size_t k = 0; k < 3; ++k) {
      const Dy c = dy_from_float(q[m[k]]);
      h.np[r] = h.np[r] + c * h.point[k].p;
      h.nq[r] = h.nq[r] + c * h.point[k].q;
    }
  }
  Dy N0, N1;
  for (std::size_t r = 0; r < 3; ++r) {
    N0 = N0 + h.np[r] * h.np[r] + h.nq[r] * h.nq[r] * *t.d;
    N1 = N1 + scaled(h.np[r] * h.nq[r], 1);
  }
  h.n2 = Surd{N0, N1, t.r * t.r, t.d};
  return h;
}

void exact_kernel_normal(const ExactHit& h, const Surd& t, const core::Profile& prof, Surd (&normal)[3],
                         bool* mid) {
  double unused = 0;
  const float nf = round_surd(h.n2, &unused, mid);
  const float y0f = core::from_bits(core::invsqrt_estimate_bits(core::bits(nf), prof.read, prof.beyond));
  const Dy y0 = dy_from_float(y0f);
  const Dy y03 = y0 * y0 * y0;
  const Dy r2 = t.r * t.r;
  // y = y0 (3/2 - (|n|^2 / 2) y0^2) = (3/2 y0 r2 - y0^3/2 N0 - y0^3/2 N1 sqrt D) / r2
  const Surd y{scaled(dy_from_int(3) * y0 * r2, -1) - scaled(y03 * h.n2.p, -1), -scaled(y03 * h.n2.q, -1), r2, t.d};
  for (std::size_t r = 0; r < 3; ++r) normal[r] = mul(Surd{h.np[r], h.nq[r], t.r, t.d}, y);
}

}  // namespace quadcheck::oracle::detail
