// quadcheck oracle: exact verification of the error bounds (bounds.hpp, check()).
//
// The exact-arithmetic kernel's values (reference (a), docs/oracle.md) are
// rebuilt here with the oracle's dyadic/surd arithmetic (exact.hpp): A, B, C,
// disc exactly; sqrt(disc), the roots, the hit point and the normal as
// (p + q sqrt D) / r. "Within" is decided exactly: the exact value lies in
// [x^ - bound, x^ + bound] with both ends exact dyadics. The observed error is
// the MPFR approximation of |x^ - x| (relative error < 2^-240) as a double.
#include <bit>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <cstdint>
#include <limits>
#include <string>

#include "exact.hpp"
#include "fast.hpp"
#include "internal.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::oracle {

bool BoundsCheck::all_within() const {
  for (const auto& q : quads)
    for (const FieldCheck& f : q)
      if (f.defined && !f.within) return false;
  if (same_hit) {
    if (t.defined && !t.within) return false;
    for (std::size_t k = 0; k < 3; ++k) {
      if (point[k].defined && !point[k].within) return false;
      if (normal[k].defined && !normal[k].within) return false;
    }
  }
  return true;
}

namespace {

using namespace detail;

constexpr double kInf = std::numeric_limits<double>::infinity();

double approx_double(const Surd& s) {
  Mp y;
  if (!approx(y.v, s)) return 0.0;
  return mpfr_get_d(y.v, MPFR_RNDN);
}

// The exact value x = s; the kernel's float kf; the bound.
FieldCheck check_surd(float kf, double bound, const Surd& s) {
  FieldCheck fc;
  fc.defined = true;
  fc.bound = bound;
  fc.exact = approx_double(s);
  if (!std::isfinite(kf)) {
    fc.observed = kInf;
    fc.within = bound == kInf;
    return fc;
  }
  const Dy k = dy_from_float(kf);
  fc.observed = std::fabs(approx_double(Surd{s.p - k * s.r, s.q, s.r, s.d}));
  if (bound == kInf) {
    fc.within = true;
  } else if (!(bound >= 0)) {
    fc.within = false;  // NaN or negative: never a valid bound
  } else {
    const Dy e = dy_from_double(bound);
    fc.within = cmp(s, k - e) >= 0 && cmp(s, k + e) <= 0;
  }
  return fc;
}

FieldCheck check_dy(float kf, double bound, const Dy& x) {
  static const Dy one = dy_from_int(1), zero{};
  return check_surd(kf, bound, Surd{x, zero, one, &zero});
}

// (-B -+ sqrt D) / (2A) as (p + q sqrt D) / r with r > 0. minus: the t0 root.
Surd kernel_root(const ExactQuad& e, bool minus) {
  const int sa = sign(e.A);
  Surd s;
  s.d = &e.D;
  s.p = sa > 0 ? -e.B : e.B;
  const int qs = (minus ? -1 : 1) * (sa > 0 ? 1 : -1);
  s.q = dy_from_int(qs);
  s.r = scaled(sa > 0 ? e.A : -e.A, 1);
  return s;
}


}  // namespace

HitCheck check_hit(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                   const VectorBounds& b, const Reference& ra) {
  // The hit: the same index and the same root as (a).
  HitCheck bc;
  if (!b.defined || domain_of(v) != Domain::kOk) return bc;
  using core::Branch;
  const int w = tr.index;
  if (w < 0 || ra.index != w) return bc;
  const ExactQuad e = exact_quad(v.quads[static_cast<std::size_t>(w)].data(), v.ray);
  const bool kernel_t0 = tr.quads[static_cast<std::size_t>(w)].branch == Branch::kNearRoot;
  const bool a_pos = sign(e.A) > 0;
  const bool ref_t0 = (ra.candidate == Candidate::kSmaller) == a_pos;
  if (kernel_t0 != ref_t0 && sign(e.D) != 0) return bc;
  bc.same_hit = true;
  const Surd t = kernel_root(e, kernel_t0);
  bc.t = check_surd(tr.t_final, b.t, t);
  const float* q = v.quads[static_cast<std::size_t>(w)].data();
  const ExactHit hit = exact_hit(q, v.ray, t);
  for (std::size_t k = 0; k < 3; ++k) bc.point[k] = check_surd(tr.point[k], b.point[k], hit.point[k]);
  Surd nr[3];
  exact_kernel_normal(hit, t, prof, nr, nullptr);
  for (std::size_t r = 0; r < 3; ++r) {
    // The kernel's normal word: n_r * y (float).
    const float kn = core::with_arith(prof, [&]<typename A>() { return A::mul(tr.gradient[r], tr.mod.result); });
    bc.normal[r] = check_surd(kn, b.normal[r], nr[r]);
  }
  return bc;
}

namespace {

// Whether a - b <= c exactly (doubles, finite): 1 yes, 0 no, -1 unknown.
// TwoSum gives a - b = s + e exactly with |e| <= ulp(s) / 2.
int diff_le(double a, double b, double c) {
  const double s = a - b, bb = s - a, e = (a - (s - bb)) - (b + bb);
  if (!std::isfinite(s) || !std::isfinite(e)) return -1;
  if (s < c) return 1;    // s <= pred(c), and s + e <= s + ulp(s)/2 < c
  if (s == c) return e <= 0 ? 1 : 0;
  return s - std::fabs(e) > c ? 0 : -1;
}

// The exact sum of up to 8 doubles (each exact: products of two floats) as
// an enclosure: a nonoverlapping expansion (Shewchuk's Grow-Expansion with
// zero elimination), so the sum is exactly zero iff no component is left;
// otherwise [s - r, s + r] with s the largest component's running sum.
Iv exact_sum(const double* x, std::size_t n) {
  double e[16];
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double q = x[i];
    std::size_t k = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double a = q, b = e[j], sum = a + b, bv = sum - a, err = (a - (sum - bv)) + (b - bv);
      q = sum;
      if (err != 0) e[k++] = err;
    }
    if (q != 0) e[k++] = q;
    m = k;
  }
  if (m == 0) return {0.0, 0.0};
  Iv r = iv_point(e[m - 1]);
  for (std::size_t j = m - 1; j-- > 0;) r = iv_add(r, iv_point(e[j]));
  return r;
}

// The half gradient n_r = c_r + sum_k q_rk (o_k + t d_k) = alpha_r + t beta_r
// (core::layout::kGradientRows), alpha and beta summed exactly: an exactly
// zero component (an axis-aligned normal) is enclosed by [0, 0].
HitEnclosure enclose_hit_affine(const float* q, const core::Ray& ray, const Iv& t) {
  HitEnclosure h = enclose_hit(q, ray, t);
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& m = core::layout::kGradientRows[r];
    double a[4], b[3];
    a[0] = q[m[3]];
    for (std::size_t k = 0; k < 3; ++k) {
      a[k + 1] = static_cast<double>(q[m[k]]) * ray.origin[k];  // exact: 48 bits
      b[k] = static_cast<double>(q[m[k]]) * ray.direction[k];
    }
    const Iv alpha = exact_sum(a, 4), beta = exact_sum(b, 3);
    const Iv n = iv_add(alpha, iv_mul(t, beta));
    // Both enclose the same value: keep their intersection.
    h.n[r] = {dmax(n.lo, h.n[r].lo), dmin(n.hi, h.n[r].hi)};
    if (iv_is_zero(alpha) && iv_is_zero(beta)) h.n[r] = {0.0, 0.0};
  }
  h.norm2 = iv_add(iv_add(iv_sqr(h.n[0]), iv_sqr(h.n[1])), iv_sqr(h.n[2]));
  return h;
}

// A FieldCheck from an enclosure x of the exact value: decided when the
// enclosure lies inside [kf - bound, kf + bound] (decided exactly) or wholly
// outside it, and the distance |kf - x| is known to 2^-10 relative with kf
// outside the enclosure, or is exactly 0 (a point enclosure at kf); then
// `observed` is the middle of its enclosure, at most the bound when within.
// (kf inside the enclosure: the error may be exactly 0, so exact arithmetic.)
// False: the caller falls back to exact arithmetic.
bool certified_field(float kf, double bound, const Iv& x, FieldCheck* out) {
  if (!iv_finite(x) || !(bound >= 0)) return false;
  FieldCheck fc;
  fc.defined = true;
  fc.bound = bound;
  fc.exact = 0.5 * x.lo + 0.5 * x.hi;
  if (!std::isfinite(kf)) {
    fc.observed = kInf;
    fc.within = bound == kInf;
    *out = fc;
    return true;
  }
  const double k = kf;
  double dlo = 0, dhi = 0;
  if (k <= x.lo) dlo = next_down(x.lo - k), dhi = next_up(x.hi - k);
  else if (k >= x.hi) dlo = next_down(k - x.hi), dhi = next_up(k - x.lo);
  else dhi = next_up(dmax(k - x.lo, x.hi - k));
  dlo = dmax(dlo, 0.0);
  if (bound == kInf) {
    fc.within = true;
  } else {
    const int up = diff_le(x.hi, k, bound), down = diff_le(k, x.lo, bound);
    if (up == 1 && down == 1) fc.within = true;
    else if (dlo > bound) fc.within = false;
    else return false;
  }
  if (x.lo == k && x.hi == k) {
    dlo = dhi = 0;  // the kernel's float is the exact value
  } else if (!(dlo > 0)) {
    return false;  // kf inside the enclosure: the error may be exactly 0, which only exact arithmetic tells
  } else if (!(dhi - dlo <= 0x1p-10 * dhi)) {
    return false;  // known to 2^-10 relative at least
  }
  fc.observed = 0.5 * dlo + 0.5 * dhi;
  if (fc.within) fc.observed = dmin(fc.observed, bound);
  *out = fc;
  return true;
}

// check_hit on enclosures from one tier of the certified filter (fast.hpp:
// stage 1's or the binary128 tier's coefficients, the roots' and the hit's
// enclosures). False: undecided.
bool check_hit_tier(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                    const VectorBounds& b, const Reference& ra, const CoeffEnclosure& c, HitCheck* out) {
  HitCheck bc;
  const std::size_t w = static_cast<std::size_t>(tr.index);
  const float* q = v.quads[w].data();
  const int sa = c.sa;
  if (sa != 1 && sa != -1) return false;
  const bool kernel_t0 = tr.quads[w].branch == core::Branch::kNearRoot;
  const bool ref_t0 = (ra.candidate == Candidate::kSmaller) == (sa > 0);
  if (kernel_t0 != ref_t0) {
    if (c.sd == 1 || c.sd == -1) {  // the exact disc is not 0: another root
      *out = bc;
      return true;
    }
    return false;
  }
  RootEnclosure re;
  if (!enclose_roots_from(c, &re)) return false;
  bc.same_hit = true;
  Iv t = kernel_t0 ? re.t0 : re.t1;
  if (!certified_field(tr.t_final, b.t, t, &bc.t)) {
    // The kernel's t inside the root's enclosure: its error may be exactly 0.
    // It is when t_final is exactly a root (root_is_float) and not the other
    // root (outside the other's enclosure); then the root is the point t_final.
    const double k = tr.t_final;
    const Iv other = kernel_t0 ? re.t1 : re.t0;
    if (!(t.lo <= k && k <= t.hi) || (other.lo <= k && k <= other.hi) || root_is_float(q, v.ray, tr.t_final) != 1)
      return false;
    t = iv_point(k);
    if (!certified_field(tr.t_final, b.t, t, &bc.t)) return false;
  }
  const HitEnclosure h = enclose_hit_affine(q, v.ray, t);
  for (std::size_t k = 0; k < 3; ++k)
    if (!certified_field(tr.point[k], b.point[k], h.p[k], &bc.point[k])) return false;
  // (a)'s normal (exact_kernel_normal): n_r y, y = y0 (3/2 - |n|^2/2 y0^2),
  // y0 the bit trick on the float nearest the exact |n|^2: certain when both
  // ends of |n|^2's enclosure round to the same normal float.
  if (!iv_finite(h.norm2) || !(h.norm2.lo >= 0x1p-126) || !(h.norm2.hi <= 0x1.fffffep127)) return false;
  const float nf = static_cast<float>(h.norm2.lo);
  if (core::bits(nf) != core::bits(static_cast<float>(h.norm2.hi))) return false;
  const float y0f = core::from_bits(core::invsqrt_estimate_bits(core::bits(nf), prof.read, prof.beyond));
  if (!std::isfinite(y0f)) return false;
  const Iv y0 = iv_point(y0f);
  const Iv y = iv_sub(iv_scale(y0, 1.5), iv_mul(iv_scale(h.norm2, 0.5), iv_mul(iv_mul(y0, y0), y0)));
  for (std::size_t r = 0; r < 3; ++r) {
    const float kn = core::with_arith(prof, [&]<typename A>() { return A::mul(tr.gradient[r], tr.mod.result); });
    if (!certified_field(kn, b.normal[r], iv_mul(h.n[r], y), &bc.normal[r])) return false;
  }
  *out = bc;
  return true;
}

// Stage 1 first, then the second tier (fast.hpp second_tier, whose narrower
// root enclosure decides most of what stage 1's leaves open on grazing rays).
bool check_hit_fast(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                    const VectorBounds& b, const Reference& ra, HitCheck* out) {
  const float* q = v.quads[static_cast<std::size_t>(tr.index)].data();
  if (check_hit_tier(v, tr, prof, b, ra, coeff_enclosure(fast_coeffs(q, v.ray)), out)) return true;
  if (!check_hit_tier(v, tr, prof, b, ra, second_tier(q, v.ray), out)) return false;
  cells().hits_tight.fetch_add(1, std::memory_order_relaxed);
  return true;
}

}  // namespace

HitCheck check_hit_certified(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                             const VectorBounds& b, const Reference& ra) {
  if (!b.defined || domain_of(v) != Domain::kOk || tr.index < 0 || ra.index != tr.index) return {};
  HitCheck h;
  if (check_hit_fast(v, tr, prof, b, ra, &h)) {
    cells().hits_fast.fetch_add(1, std::memory_order_relaxed);
    return h;
  }
  cells().hits_exact.fetch_add(1, std::memory_order_relaxed);
  return check_hit(v, tr, prof, b, ra);
}

// ---- check_certified: every field from enclosures first ----------------------

namespace {

using core::Branch;

bool computes_roots(Branch br) { return br == Branch::kBehind || br == Branch::kNearRoot || br == Branch::kFarRoot; }

// The fields of one quadric that check() defines, as a mask (bit f: field
// f of kQuadFields): A, B, C always; disc unless the kernel left at A == 0;
// sqrt(disc) and the roots when the kernel computed them and the exact roots
// exist (exact A != 0, exact disc >= 0). -1: this tier's signs leave that open.
int defined_fields(Branch br, int sa, int sd) {
  int m = 0b111;
  if (br != Branch::kAZero) m |= 1 << 3;
  if (!computes_roots(br)) return m;
  if (sa == 2 || sd == 2) return -1;
  return sa != 0 && sd >= 0 ? m | 0b1110000 : m;
}

// The fields in `todo` that one tier's enclosures decide (certified_field);
// returns their mask.
// The sign of a sum of doubles, exactly (an expansion; no overflow: the
// callers' values are below 2^800).
int sign_of_sum(std::initializer_list<double> xs) {
  ExpansionD e;
  for (const double x : xs) e.add(x);
  return e.sign();
}

// certified_field for stage 1's own form of A, B, C and disc: the exact
// value x within e of the double m, the reals [m - e, m + e] (bound()'s
// kEnclosure form, bounds.cpp dist_around: its bound is |kf - m| + e
// rounded up, so the outward-rounded interval of coeff_enclosure, an ulp of
// m wider, could never show it holds). kf - m = s + err exactly (TwoSum);
// |kf - x| lies in [|s + err| - e, |s + err| + e]; "within" and "kf outside"
// are signs of sums of these doubles, taken exactly. False: undecided.
bool certified_field_around(float kf, double bound, double m, double e, FieldCheck* out) {
  if (!std::isfinite(m) || !std::isfinite(e) || !(bound >= 0)) return false;
  FieldCheck fc;
  fc.defined = true;
  fc.bound = bound;
  fc.exact = m;
  if (!std::isfinite(kf)) {
    fc.observed = kInf;
    fc.within = bound == kInf;
    *out = fc;
    return true;
  }
  const double k = kf, s = k - m, bb = s - k, err = (k - (s - bb)) - (m + bb);
  if (e == 0 && s == 0) {  // x = m = kf (s == 0 only when k == m: err is 0)
    fc.observed = 0, fc.within = true;
    *out = fc;
    return true;
  }
  const double sg = s > 0 ? 1 : -1, as = sg * s, ae = sg * err;  // |kf - m| = as + ae
  if (sign_of_sum({as, ae, -e}) <= 0) return false;       // kf may be x: only exact arithmetic tells
  if (!(2 * e <= 0x1p-11 * as)) return false;             // the distance to 2^-10 relative
  if (bound == kInf || sign_of_sum({bound, -as, -ae, -e}) >= 0) fc.within = true;
  else if (sign_of_sum({as, ae, -e, -bound}) > 0) fc.within = false;
  else return false;
  fc.observed = fc.within ? dmin(as, bound) : as;
  *out = fc;
  return true;
}

// With stage 1's coefficients fc (tier 1), A, B, C and disc are decided in
// their midpoint-radius form (certified_field_around); the roots, and every
// field of the other tiers, from intervals.
int fields_from(const core::QuadTrace& t, const QuadBounds& qb, const CoeffEnclosure& c, int todo,
                std::array<FieldCheck, kQuadFields>& f, const FastCoeffs* fc = nullptr) {
  const float kf[kQuadFields] = {t.A, t.B, t.C, t.disc, t.ds, t.t0, t.t1};
  const double bd[kQuadFields] = {qb.A, qb.B, qb.C, qb.disc, qb.ds, qb.t0, qb.t1};
  Iv x[kQuadFields] = {c.A, c.B, c.C, c.D, {}, {}, {}};
  if (todo & 0b1110000) {
    RootEnclosure re;
    if (enclose_roots_from(c, &re)) x[4] = re.ds, x[5] = re.t0, x[6] = re.t1;
    else todo &= 0b1111;
  }
  int done = 0;
  if (fc) {
    const double m[4] = {fc->A, fc->B, fc->C, fc->D}, e[4] = {fc->eA, fc->eB, fc->eC, fc->eD};
    for (std::size_t k = 0; k < 4; ++k)
      if ((todo >> k & 1) && certified_field_around(kf[k], bd[k], m[k], e[k], &f[k])) done |= 1 << k;
    todo &= ~0b1111;
  }
  for (std::size_t k = 0; k < kQuadFields; ++k)
    if ((todo >> k & 1) && certified_field(kf[k], bd[k], x[k], &f[k])) done |= 1 << k;
  return done;
}

// A dyadic field (A, B, C, disc) from an expansion (fast.hpp) of its exact
// value x: x - kf, and x - kf -+ bound, summed exactly (TwoSum; every
// component a multiple of 2^-1074 at least, and a sum of such multiples
// rounds exactly when it is subnormal), so the zero error and "within" are
// exact; the observed error is the enclosure of x - kf, known to 2^-10
// relative. False when the sums would not fit the storage, or kf is not
// finite (certified_field has decided that case).
template <typename E>
bool expansion_field(float kf, double bound, const E& x, FieldCheck* out) {
  using T = typename E::Value;
  if (!std::isfinite(kf) || !(bound >= 0) || x.m > E::kCap - 2) return false;
  FieldCheck fc;
  fc.defined = true;
  fc.bound = bound;
  const Iv xe = x.enclosure();
  fc.exact = 0.5 * xe.lo + 0.5 * xe.hi;
  E d;
  d.assign(x);
  d.add(-static_cast<T>(kf));
  if (d.m == 0) {
    fc.observed = 0;
    fc.within = true;
    *out = fc;
    return true;
  }
  const Iv de = d.enclosure();
  const double dlo = de.lo > 0 ? de.lo : -de.hi, dhi = de.lo > 0 ? de.hi : -de.lo;
  if (!(dlo > 0) || !(dhi - dlo <= 0x1p-10 * dhi)) return false;
  if (bound == kInf || dhi <= bound) {
    fc.within = true;  // |x - kf| <= dhi
  } else if (dlo > bound) {
    fc.within = false;
  } else {  // the enclosure straddles the bound: exactly
    E up, down;
    up.assign(d), down.assign(d);
    up.add(-static_cast<T>(bound));   // x - kf - bound <= 0
    down.add(static_cast<T>(bound));  // x - kf + bound >= 0
    fc.within = up.sign() <= 0 && down.sign() >= 0;
  }
  fc.observed = 0.5 * dlo + 0.5 * dhi;
  if (fc.within) fc.observed = dmin(fc.observed, bound);
  *out = fc;
  return true;
}

// The fields in need & ~done from expansions of type E (doubles or
// binary128): the dyadic ones exactly (expansion_field), the roots from the
// expansions' enclosures; `need` first from their exact signs when it is
// still open. False when A, B, C and disc do not fit E's storage.
template <typename E>
bool fields_from_expansions(const float* q, const core::Ray& ray, const core::QuadTrace& t, const QuadBounds& qb,
                            int& need, int& done, std::array<FieldCheck, kQuadFields>& f) {
  E ea, eb, ec, ed;
  // disc and the roots need all four; A, B or C alone only their own.
  if (need < 0 || (need & ~done & 0b1111000)) {
    if (!coeff_expansions(q, ray, ea, eb, ec, ed)) return false;
  } else {
    const TermsOf<E> terms(q, ray);
    if (need & ~done & 1) terms.A(ea), ea.compress();
    if (need & ~done & 2) terms.B(eb), eb.compress();
    if (need & ~done & 4) terms.C(ec), ec.compress();
  }
  if (need < 0) need = defined_fields(t.branch, ea.sign(), ed.sign());
  const float kf[4] = {t.A, t.B, t.C, t.disc};
  const double bd[4] = {qb.A, qb.B, qb.C, qb.disc};
  const E* xs[4] = {&ea, &eb, &ec, &ed};
  for (std::size_t k = 0; k < 4; ++k)
    if ((need >> k & 1) && !(done >> k & 1) && expansion_field(kf[k], bd[k], *xs[k], &f[k])) done |= 1 << k;
  if (need & ~done & 0b1110000) {
    CoeffEnclosure c;
    c.sa = ea.sign(), c.sb = eb.sign(), c.sc = ec.sign(), c.sd = ed.sign();
    c.A = ea.enclosure(), c.B = eb.enclosure(), c.C = ec.enclosure(), c.D = ed.enclosure();
    c.bpos = c.sb >= 0;
    c.disc_exact = true;
    done |= fields_from(t, qb, c, need & ~done & 0b1110000, f);
  }
  return true;
}

// Whether quadric y of a vector repeats quadric x: the same coefficient
// words, so the same exact values along the same ray, and the same kernel
// floats, branch and bounds (they are functions of those words; compared
// anyway, by encoding). Then its checks are x's. Fuzz inputs repeat
// quadrics often (the mutator duplicates them; crossover and short raw
// inputs do too).
bool same_quadric(const vectors::Vector& v, const core::Trace& tr, const VectorBounds& b, std::size_t x,
                  std::size_t y) {
  if (!core::same_words(v.quads[x], v.quads[y])) return false;
  const core::QuadTrace &s = tr.quads[x], &t = tr.quads[y];
  const QuadBounds &p = b.quads[x], &r = b.quads[y];
  auto same_d = [](double a, double c) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(c); };
  return s.branch == t.branch && core::bits(s.A) == core::bits(t.A) && core::bits(s.B) == core::bits(t.B) &&
         core::bits(s.C) == core::bits(t.C) && core::bits(s.disc) == core::bits(t.disc) &&
         core::bits(s.ds) == core::bits(t.ds) && core::bits(s.t0) == core::bits(t.t0) &&
         core::bits(s.t1) == core::bits(t.t1) && same_d(p.A, r.A) && same_d(p.B, r.B) && same_d(p.C, r.C) &&
         same_d(p.disc, r.disc) && same_d(p.ds, r.ds) && same_d(p.t0, r.t0) && same_d(p.t1, r.t1);
}

}  // namespace

BoundsCheck check_certified(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                            const VectorBounds& b, const Reference& ref_a, const HitCheck* hit) {
  BoundsCheck bc;
  if (!b.defined || domain_of(v) != Domain::kOk) return bc;
  bc.defined = true;
  const std::size_t n = static_cast<std::size_t>(v.num_quads);
  bc.quads.resize(n);
  Stage1Lanes lanes;
  if (n > 0) stage1_lanes(v.quads.front().data(), n, v.ray, &lanes);
  std::uint64_t fast = 0, slow = 0;
  RepeatTable seen;
  for (std::size_t x = 0; x < n; ++x) {
    const float* q = v.quads[x].data();
    const core::QuadTrace& t = tr.quads[x];
    const QuadBounds& qb = b.quads[x];
    auto& f = bc.quads[x];
    const std::int32_t first = seen.find_or_add(v, x);
    if (first >= 0 && same_quadric(v, tr, b, static_cast<std::size_t>(first), x)) {
      f = bc.quads[static_cast<std::size_t>(first)];
      continue;
    }
    // Stage 1, then double expansions where they fit, else binary128 and
    // binary128 expansions (the order of fast.hpp second_tier), then GMP.
    const FastCoeffs fc = fast_coeffs_of(lanes.at(x));
    const CoeffEnclosure c = coeff_enclosure(fc);
    int need = defined_fields(t.branch, c.sa, c.sd);
    int done = fields_from(t, qb, c, need < 0 ? 0b1111 : need, f, &fc);
    const bool open = need < 0 || done != need;
    if (open && !fields_from_expansions<ExpansionD>(q, v.ray, t, qb, need, done, f)) {
      const CoeffEnclosure c2 = tight_coeffs(q, v.ray);
      if (need < 0) need = defined_fields(t.branch, c2.sa, c2.sd);
      if (need >= 0) done |= fields_from(t, qb, c2, need & ~done, f);
      if (need < 0 || done != need) fields_from_expansions<Expansion>(q, v.ray, t, qb, need, done, f);
    }
    if (need >= 0 && done == need) {
      fast += static_cast<std::uint64_t>(std::popcount(static_cast<unsigned>(need)));
      continue;
    }
    // What is left: exact arithmetic, as check() does it.
    const ExactQuad e = exact_quad(q, v.ray);
    if (need < 0) need = defined_fields(t.branch, sign(e.A), sign(e.D));
    fast += static_cast<std::uint64_t>(std::popcount(static_cast<unsigned>(done & need)));
    static const Dy one = dy_from_int(1), zero{};
    const Dy* dys[4] = {&e.A, &e.B, &e.C, &e.D};
    const float kf[kQuadFields] = {t.A, t.B, t.C, t.disc, t.ds, t.t0, t.t1};
    const double bd[kQuadFields] = {qb.A, qb.B, qb.C, qb.disc, qb.ds, qb.t0, qb.t1};
    for (std::size_t k = 0; k < kQuadFields; ++k) {
      if (!(need >> k & 1) || (done >> k & 1)) continue;
      ++slow;
      if (k < 4) f[k] = check_dy(kf[k], bd[k], *dys[k]);
      else if (k == 4) f[k] = check_surd(kf[k], bd[k], Surd{zero, one, one, &e.D});
      else f[k] = check_surd(kf[k], bd[k], kernel_root(e, k == 5));
    }
  }
  cells().fields_fast.fetch_add(fast, std::memory_order_relaxed);
  cells().fields_exact.fetch_add(slow, std::memory_order_relaxed);
  if (tr.index < 0) return bc;
  const HitCheck h = hit ? *hit : check_hit_certified(v, tr, prof, b, ref_a);
  bc.same_hit = h.same_hit;
  bc.t = h.t;
  bc.point = h.point;
  bc.normal = h.normal;
  return bc;
}

std::string certified_mismatch(const FieldCheck& a, const FieldCheck& x) {
  auto bits = [](const FieldCheck& c) { return std::string(c.defined ? "defined" : "undefined") + (c.within ? ", within" : ", outside"); };
  if (a.defined != x.defined || (x.defined && a.within != x.within)) return bits(a) + " against exact " + bits(x);
  if (!x.defined) return {};
  const bool ok = std::isinf(x.observed) ? std::isinf(a.observed)
                  : x.observed == 0     ? a.observed == 0
                                        : std::fabs(a.observed - x.observed) <= 0x1p-10 * x.observed;
  if (ok) return {};
  char line[96];
  std::snprintf(line, sizeof line, "observed %.17g against exact %.17g", a.observed, x.observed);
  return line;
}

std::string certified_mismatch(const BoundsCheck& f, const BoundsCheck& e) {
  auto one = [](const char* name, const FieldCheck& a, const FieldCheck& x) {
    const std::string d = certified_mismatch(a, x);
    return d.empty() ? d : std::string(name) + ": " + d;
  };
  if (f.defined != e.defined || f.quads.size() != e.quads.size() || f.same_hit != e.same_hit)
    return "defined, quadric count or same_hit";
  for (std::size_t x = 0; x < e.quads.size(); ++x)
    for (std::size_t k = 0; k < kQuadFields; ++k) {
      const std::string d = one(field_name(static_cast<Field>(k)), f.quads[x][k], e.quads[x][k]);
      if (!d.empty()) return "quad " + std::to_string(x) + " " + d;
    }
  if (!e.same_hit) return {};
  std::string d = one("t", f.t, e.t);
  for (std::size_t k = 0; k < 3 && d.empty(); ++k) d = one("point", f.point[k], e.point[k]);
  for (std::size_t k = 0; k < 3 && d.empty(); ++k) d = one("normal", f.normal[k], e.normal[k]);
  return d;
}


BoundsCheck check(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                  const VectorBounds& b) {
  BoundsCheck bc;
  if (!b.defined || domain_of(v) != Domain::kOk) return bc;
  bc.defined = true;
  const std::size_t n = static_cast<std::size_t>(v.num_quads);
  std::vector<ExactQuad> ex;
  ex.reserve(n);
  bc.quads.resize(n);
  using core::Branch;
  for (std::size_t x = 0; x < n; ++x) {
    ex.push_back(exact_quad(v.quads[x].data(), v.ray));
    const ExactQuad& e = ex.back();
    const core::QuadTrace& t = tr.quads[x];
    const QuadBounds& qb = b.quads[x];
    auto& f = bc.quads[x];
    f[0] = check_dy(t.A, qb.A, e.A);
    f[1] = check_dy(t.B, qb.B, e.B);
    f[2] = check_dy(t.C, qb.C, e.C);
    if (t.branch != Branch::kAZero) f[3] = check_dy(t.disc, qb.disc, e.D);
    const bool roots = t.branch == Branch::kBehind || t.branch == Branch::kNearRoot || t.branch == Branch::kFarRoot;
    if (roots && sign(e.A) != 0 && sign(e.D) >= 0) {
      static const Dy one = dy_from_int(1), zero{};
      f[4] = check_surd(t.ds, qb.ds, Surd{zero, one, one, &e.D});
      f[5] = check_surd(t.t0, qb.t0, kernel_root(e, true));
      f[6] = check_surd(t.t1, qb.t1, kernel_root(e, false));
    }
  }
  // The hit: the same index and the same root as (a).
  if (tr.index < 0) return bc;
  Options opt;
  opt.profile = prof;
  const HitCheck h = check_hit(v, tr, prof, b, reference(v, Which::kExactKernel, opt));
  bc.same_hit = h.same_hit;
  bc.t = h.t;
  bc.point = h.point;
  bc.normal = h.normal;
  return bc;
}

}  // namespace quadcheck::oracle
