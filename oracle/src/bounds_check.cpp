// quadcheck oracle: exact verification of the error bounds (bounds.hpp, check()).
//
// The exact-arithmetic kernel's values (reference (a), docs/oracle.md) are
// rebuilt here with the oracle's dyadic/surd arithmetic (exact.hpp): A, B, C,
// disc exactly; sqrt(disc), the roots, the hit point and the normal as
// (p + q sqrt D) / r. "Within" is decided exactly: the exact value lies in
// [x^ - bound, x^ + bound] with both ends exact dyadics. The observed error is
// the MPFR approximation of |x^ - x| (relative error < 2^-240) as a double.
#include <cmath>
#include <limits>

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

// Stage 1 first, then the binary128 tier (whose narrower root enclosure
// decides most of what stage 1's leaves open on grazing rays).
bool check_hit_fast(const vectors::Vector& v, const core::Trace& tr, const core::Profile& prof,
                    const VectorBounds& b, const Reference& ra, HitCheck* out) {
  const float* q = v.quads[static_cast<std::size_t>(tr.index)].data();
  if (check_hit_tier(v, tr, prof, b, ra, coeff_enclosure(fast_coeffs(q, v.ray)), out)) return true;
  if (!check_hit_tier(v, tr, prof, b, ra, tight_coeffs(q, v.ray), out)) return false;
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
