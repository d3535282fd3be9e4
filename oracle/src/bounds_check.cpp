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
