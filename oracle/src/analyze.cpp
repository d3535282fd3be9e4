// quadcheck oracle: both references, every decision exact (docs/oracle.md).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>

#include "exact.hpp"
#include "fast.hpp"
#include "internal.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::oracle {

namespace detail {

CounterCells& cells() {
  static CounterCells c;
  return c;
}

namespace {

void bump(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

// Per-call tallies of the per-quadric and per-comparison counters, added to
// the shared atomics once per call (a locked add per quadric cost ~7% of
// reference() on 50-quadric scenes).
struct Tally {
  std::uint64_t quads_fast = 0, quads_exact = 0, quads_tight = 0, compares_fast = 0, compares_exact = 0;
  void flush() const {
    auto add = [](std::atomic<std::uint64_t>& c, std::uint64_t n) {
      if (n) c.fetch_add(n, std::memory_order_relaxed);
    };
    add(cells().quads_fast, quads_fast), add(cells().quads_exact, quads_exact);
    add(cells().quads_tight, quads_tight), add(cells().compares_fast, compares_fast);
    add(cells().compares_exact, compares_exact);
  }
};

Sign to_sign(int s) { return s < 0 ? Sign::kNeg : (s > 0 ? Sign::kPos : Sign::kZero); }

// One quadric's working state during an analysis.
struct QuadState {
  // User-provided: value-initialising a vector of these then runs only the
  // member initialisers below, not a zero fill of the whole object first
  // (GCC emitted a `rep stos` per element: a fifth of reference()'s time).
  QuadState() {}
  const float* q = nullptr;
  QuadInfo info;
  bool fast = false;   // the filter decided; the intervals below are valid
  bool tight = false;  // ... from the binary128 tier (else from stage 1's double bounds)
  Iv smaller{0, 0}, larger{0, 0}, linear{0, 0};
  std::optional<ExactQuad> ex;

  const ExactQuad& exact(const core::Ray& ray) {
    if (!ex) ex = exact_quad(q, ray);
    return *ex;
  }
  Iv interval(Candidate c) const {
    return c == Candidate::kSmaller ? smaller : (c == Candidate::kLarger ? larger : linear);
  }
};

// The exact root `c` of quadric `e` as (p + q sqrt(D)) / r, r > 0.
Surd exact_root(const ExactQuad& e, Candidate c) {
  Surd s;
  s.d = &e.D;
  if (c == Candidate::kLinear) {  // -C/B
    const int sb = sign(e.B);
    s.p = sb > 0 ? -e.C : e.C;
    s.q = Dy{};
    s.r = sb > 0 ? e.B : -e.B;
    return s;
  }
  // (-B -+ sqrt D) / (2A) = (-sA B -+ sqrt D) / (2|A|)
  const int sa = sign(e.A);
  s.p = sa > 0 ? -e.B : e.B;
  s.q = dy_from_int(c == Candidate::kSmaller ? -1 : 1);
  s.r = scaled(sa > 0 ? e.A : -e.A, 1);
  return s;
}

// The decisions from one tier's signs and enclosures (fast.hpp: stage 1's
// double bounds, or the binary128 tier). True when every decision the two
// references need is certain.
bool decide_from(QuadState& s, const CoeffEnclosure& c, double eps) {
  QuadInfo& qi = s.info;
  if (c.sa == 2) return false;
  if (c.sa == 0) {
    if (c.sb == 2) return false;
    if (c.sb == 0) {
      if (c.sc == 2) return false;
      qi.sign_a = Sign::kZero, qi.sign_b = Sign::kZero, qi.sign_c = to_sign(c.sc);
      return true;
    }
    const Iv lin = iv_div(iv_neg(c.C), c.B);
    if (!iv_finite(lin)) return false;
    const int cl = iv_vs(lin, eps);
    if (cl == 0) return false;
    qi.sign_a = Sign::kZero, qi.sign_b = to_sign(c.sb), qi.linear_vs_eps = to_sign(cl);
    s.linear = lin;
    return true;
  }
  // A double root only when the disc is known to be exactly 0 (exact_coeffs_q);
  // else it is left to exact arithmetic.
  if (c.sd == 2 || (c.sd == 0 && !c.disc_exact)) return false;
  if (c.sd < 0) {
    qi.sign_a = to_sign(c.sa), qi.sign_disc = Sign::kNeg;
    return true;
  }
  RootEnclosure re;
  if (!enclose_roots_from(c, &re)) return false;
  const Iv sm = c.sa > 0 ? re.t0 : re.t1, lg = c.sa > 0 ? re.t1 : re.t0;
  const int cs = iv_vs(sm, eps), cg = iv_vs(lg, eps);
  if (cs == 0 || cg == 0) return false;
  qi.sign_a = to_sign(c.sa), qi.sign_disc = to_sign(c.sd);
  qi.smaller_vs_eps = to_sign(cs), qi.larger_vs_eps = to_sign(cg);
  s.smaller = sm, s.larger = lg;
  return true;
}

// The filter: stage 1 in double, then where it cannot decide the second
// tier (fast.hpp second_tier: exact double expansions where they fit, else
// binary128), then binary128 expansions (exact: an exactly zero or tiny disc
// with operands too long for the doubles' storage). True when every
// decision is certain.
bool fast_decide(QuadState& s, const Stage1<double>& s1, const core::Ray& ray, double eps) {
  const FastCoeffs fc = fast_coeffs_of(s1);
  QuadInfo& qi = s.info;
  qi.A = fc.A, qi.A_err = fc.eA, qi.B = fc.B, qi.B_err = fc.eB;
  qi.C = fc.C, qi.C_err = fc.eC, qi.disc = fc.D, qi.disc_err = fc.eD;
  // A certainly nonzero A and a certainly negative disc (about half the
  // quadrics of a camera scene: the ray misses) need no interval: the signs
  // decide, as decide_from would from the same bounds.
  const int sa = sign_with_bound(fc.A, fc.eA, fc.MA);
  if ((sa == 1 || sa == -1) && (fc.MB != 0 || fc.MC != 0) && sign_with_bound(fc.D, fc.eD, 1.0) == -1) {
    qi.sign_a = to_sign(sa), qi.sign_disc = Sign::kNeg;
    return true;
  }
  if (decide_from(s, coeff_enclosure(fc), eps)) return true;
  // (When the second tier was the exact double expansions, binary128's
  // would be the same exact values: nothing more to try before GMP.)
  const CoeffEnclosure c2 = second_tier(s.q, ray);
  CoeffEnclosure x;
  if (!decide_from(s, c2, eps) &&
      (c2.disc_exact || !exact_coeffs_in<Expansion>(s.q, ray, &x) || !decide_from(s, x, eps)))
    return false;
  s.tight = true;
  return true;
}

// The binary128 tier's enclosure of candidate c of a quadric the filter
// decided (so its signs are known); false when it is not finite.
bool tight_interval(const QuadState& s, Candidate c, const core::Ray& ray, Iv* out) {
  const CoeffEnclosure t = tight_coeffs(s.q, ray);
  if (c == Candidate::kLinear) {
    *out = iv_div(iv_neg(t.C), t.B);
    return iv_finite(*out);
  }
  RootEnclosure re;
  if (!enclose_roots_from(t, &re)) return false;
  const bool a_pos = s.info.sign_a == Sign::kPos;
  *out = (c == Candidate::kSmaller) == a_pos ? re.t0 : re.t1;
  return true;
}

void exact_decide(QuadState& s, const core::Ray& ray, const Dy& eps) {
  const ExactQuad& e = s.exact(ray);
  QuadInfo& qi = s.info;
  qi = QuadInfo{};
  qi.exact_path = true;
  qi.A = to_double(e.A), qi.B = to_double(e.B), qi.C = to_double(e.C), qi.disc = to_double(e.D);
  qi.A_err = std::fabs(qi.A) * 0x1p-53, qi.B_err = std::fabs(qi.B) * 0x1p-53;
  qi.C_err = std::fabs(qi.C) * 0x1p-53, qi.disc_err = std::fabs(qi.disc) * 0x1p-53;
  const int sa = sign(e.A);
  qi.sign_a = to_sign(sa);
  if (sa == 0) {
    const int sb = sign(e.B);
    qi.sign_b = to_sign(sb);
    if (sb == 0) {
      qi.sign_c = to_sign(sign(e.C));
    } else {
      qi.linear_vs_eps = to_sign(cmp(exact_root(e, Candidate::kLinear), eps));
    }
    return;
  }
  const int sd = sign(e.D);
  qi.sign_disc = to_sign(sd);
  if (sd < 0) return;
  qi.smaller_vs_eps = to_sign(cmp(exact_root(e, Candidate::kSmaller), eps));
  qi.larger_vs_eps = to_sign(cmp(exact_root(e, Candidate::kLarger), eps));
}

// sign(t_x - t_y) for two candidates.
int compare(QuadState& x, Candidate cx, QuadState& y, Candidate cy, const core::Ray& ray,
            bool force_exact, Tally& tally) {
  if (!force_exact && x.fast && y.fast) {
    const Iv a = x.interval(cx), b = y.interval(cy);
    if (a.hi < b.lo) return ++tally.compares_fast, -1;
    if (a.lo > b.hi) return ++tally.compares_fast, 1;
  }
  // The same candidate of the same coefficient words (a repeated quadric):
  // the same exact root.
  if (!force_exact && cx == cy &&
      std::equal(x.q, x.q + core::layout::kCoeffsPerQuad, y.q, [](float a, float b) { return core::bits(a) == core::bits(b); }))
    return ++tally.compares_fast, 0;
  ++tally.compares_exact;
  const ExactQuad& ex = x.exact(ray);
  const ExactQuad& ey = y.exact(ray);
  return cmp(exact_root(ex, cx), exact_root(ey, cy));
}

// sign(t_x - 1000000.125).
int compare_cap(QuadState& x, Candidate cx, const core::Ray& ray, bool force_exact, Tally& tally) {
  if (!force_exact && x.fast) {
    const Iv a = x.interval(cx);
    if (a.hi < kCap) return ++tally.compares_fast, -1;
    if (a.lo > kCap) return ++tally.compares_fast, 1;
  }
  ++tally.compares_exact;
  static const Dy cap = dy_from_float(core::kInitialTFinal);
  return cmp(exact_root(x.exact(ray), cx), cap);
}

// The scan: the first of the smallest candidates; with_cap: below 1000000.125.
int scan(std::vector<QuadState>& qs, bool kernel, const core::Ray& ray, bool force_exact, Tally& tally) {
  int win = -1;
  Candidate cw = Candidate::kNone;
  for (std::size_t x = 0; x < qs.size(); ++x) {
    const Candidate c = kernel ? qs[x].info.kernel_candidate : qs[x].info.truth_candidate;
    if (c == Candidate::kNone) continue;
    bool take;
    if (win < 0) take = !kernel || compare_cap(qs[x], c, ray, force_exact, tally) < 0;
    else take = compare(qs[x], c, qs[static_cast<std::size_t>(win)], cw, ray, force_exact, tally) < 0;
    if (take) win = static_cast<int>(x), cw = c;
  }
  return win;
}

// The matrix rows the kernel's normal uses: n = rows * (p, 1).

bool word_of(const Iv& v, float* out) {
  if (!iv_finite(v)) return false;
  if (v.lo == 0 && v.hi == 0) return *out = 0.0F, true;  // an exact zero is +0
  const float a = static_cast<float>(v.lo), b = static_cast<float>(v.hi);  // RN, monotone
  if (core::bits(a) != core::bits(b)) return false;
  *out = a;
  return true;
}

// Output words from an enclosure t of the root; false when an enclosure
// straddles a rounding boundary (or overflows, or the normal is near-singular).
bool outputs_at(Which which, const float* q, const Iv& t, const core::Ray& ray, const core::Profile& prof,
                Reference& out) {
  const HitEnclosure h = enclose_hit(q, ray, t);
  const Iv* p = h.p;
  const Iv* n = h.n;
  const Iv norm2 = h.norm2;
  if (!iv_finite(norm2) || !(norm2.lo > 0)) return false;
  Iv nn[3];
  if (which == Which::kGeometric) {
    const Iv len = iv_sqrt(norm2);
    if (!(len.lo > 0)) return false;
    for (std::size_t r = 0; r < 3; ++r) nn[r] = iv_div(n[r], len);
  } else {
    // calcInvSqRoot on float(|n|^2), its Newton step exact:
    // y = y0 (3/2 - |n|^2 y0^2 / 2); y0^2/2 is exact in double.
    const float f_lo = static_cast<float>(norm2.lo), f_hi = static_cast<float>(norm2.hi);
    if (core::bits(f_lo) != core::bits(f_hi)) return false;
    const double y0 = core::from_bits(core::invsqrt_estimate_bits(core::bits(f_lo), prof.read, prof.beyond));
    const double k = 0.5 * (y0 * y0);
    const Iv y = iv_scale(iv_sub(iv_point(1.5), iv_scale(norm2, k)), y0);
    for (std::size_t r = 0; r < 3; ++r) nn[r] = iv_mul(n[r], y);
  }
  core::Words8 w = out.words;
  if (!word_of(t, &w[core::layout::kOutT])) return false;
  for (std::size_t k = 0; k < 3; ++k) {
    if (!word_of(p[k], &w[core::layout::kOutPoint + k])) return false;
    if (!word_of(nn[k], &w[core::layout::kOutNormal + k])) return false;
  }
  out.words = w;
  auto mid = [](const Iv& v) { return 0.5 * v.lo + 0.5 * v.hi; };
  out.t = mid(t);
  for (std::size_t k = 0; k < 3; ++k) out.point[k] = mid(p[k]), out.normal[k] = mid(nn[k]);
  return true;
}

// From the filter's enclosure of the root, then (when that leaves a word
// uncertain and the enclosure came from stage 1) from the binary128 tier's.
bool fast_outputs(Which which, const QuadState& s, Candidate c, const core::Ray& ray,
                  const core::Profile& prof, Reference& out) {
  if (outputs_at(which, s.q, s.interval(c), ray, prof, out)) return true;
  Iv t;
  if (s.tight || !tight_interval(s, c, ray, &t) || !outputs_at(which, s.q, t, ray, prof, out)) return false;
  bump(cells().outputs_tight);
  return true;
}

void exact_outputs(Which which, QuadState& s, Candidate c, const core::Ray& ray,
                   const core::Profile& prof, Reference& out) {
  const ExactQuad& e = s.exact(ray);
  const Dy& D = e.D;
  const Surd t = exact_root(e, c);
  bool mid = false;
  core::Words8 w = out.words;
  w[core::layout::kOutT] = round_surd(t, &out.t, &mid);
  const ExactHit hit = exact_hit(s.q, ray, t);
  const Surd* p = hit.point;
  for (std::size_t k = 0; k < 3; ++k)
    w[core::layout::kOutPoint + k] = round_surd(p[k], &out.point[k], &mid);
  const Dy* np = hit.np;
  const Dy* nq = hit.nq;
  const Surd& n2 = hit.n2;
  const Dy& N0 = n2.p;  // |n|^2 t.r^2 = N0 + N1 sqrt D
  const Dy& N1 = n2.q;
  const bool singular = sign(n2) == 0;
  out.normal_defined = !singular;
  if (which == Which::kGeometric) {
    if (singular) {
      for (std::size_t r = 0; r < 3; ++r) {
        w[core::layout::kOutNormal + r] = core::from_bits(core::kCanonicalNan);
        out.normal[r] = std::numeric_limits<double>::quiet_NaN();
      }
    } else {
      Mp len;
      approx(len.v, Surd{N0, N1, dy_from_int(1), &D});
      mpfr_sqrt(len.v, len.v, MPFR_RNDN);
      for (std::size_t r = 0; r < 3; ++r) {
        const Surd v{np[r], nq[r], dy_from_int(1), &D};
        Mp y;
        float word = 0.0F;
        double approx_d = 0;
        if (approx(y.v, v)) {
          // v (1+g3), |n| t.r (1+g3)(1+d)^(1/2)..., one division: relative
          // error < 2^-(kPrec-5) <= 2^-kApproxBits.
          mpfr_div(y.v, y.v, len.v, MPFR_RNDN);
          approx_d = mpfr_get_d(y.v, MPFR_RNDN);
          const int sv = sign(v);
          word = round_to_float(
              y.v,
              [&](const Dy& m) {
                // sign(v / sqrt(N) - m)
                const int sm = sign(m);
                if (sm == 0) return sv;
                if (sv != sm) return sv;
                const Dy m2 = m * m;
                const int sq = sign_surd(np[r] * np[r] + nq[r] * nq[r] * D - m2 * N0,
                                         scaled(np[r] * nq[r], 1) - m2 * N1, D);
                return sv > 0 ? sq : -sq;
              },
              &mid);
        }
        w[core::layout::kOutNormal + r] = word;
        out.normal[r] = approx_d;
      }
    }
  } else {
    Surd nr[3];
    exact_kernel_normal(hit, t, prof, nr, &mid);
    for (std::size_t r = 0; r < 3; ++r)
      w[core::layout::kOutNormal + r] = round_surd(nr[r], &out.normal[r], &mid);
  }
  out.words = w;
  if (mid) bump(cells().midpoints_exact);
}

void fill_reference(Which which, std::vector<QuadState>& qs, int win, const vectors::Vector& v,
                    const Options& opt, Reference& out) {
  out.which = which;
  out.defined = true;
  out.words = v.out_init;
  out.index = win;
  out.normal_defined = true;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (win < 0) {
    out.candidate = Candidate::kNone;
    out.words[core::layout::kOutT] = -1.0F;
    out.t = nan;
    out.point = {nan, nan, nan};
    out.normal = {nan, nan, nan};
    return;
  }
  QuadState& s = qs[static_cast<std::size_t>(win)];
  const Candidate c = which == Which::kExactKernel ? s.info.kernel_candidate : s.info.truth_candidate;
  out.candidate = c;
  out.words[core::layout::kOutIndex] = static_cast<float>(win);
  if (!opt.force_exact && s.fast && fast_outputs(which, s, c, v.ray, opt.profile, out)) {
    bump(cells().outputs_fast);
    return;
  }
  bump(cells().outputs_exact);
  exact_outputs(which, s, c, v.ray, opt.profile, out);
}

}  // namespace

// Branch, candidates and per-quadric kind from the exact decisions.
bool derive(QuadInfo& qi) {
  using core::Branch;
  const auto pos = [](Sign s) { return s == Sign::kPos; };
  qi.kernel_candidate = Candidate::kNone;
  qi.truth_candidate = Candidate::kNone;
  qi.geometry = Class::kAgreesExactly;
  qi.ray_in_surface = false;
  if (qi.sign_a == Sign::kZero) {
    qi.exact_branch = Branch::kAZero;
    if (qi.sign_b == Sign::kZero) {
      qi.ray_in_surface = qi.sign_c == Sign::kZero;
    } else if (pos(qi.linear_vs_eps)) {
      qi.truth_candidate = Candidate::kLinear;
      qi.geometry = Class::kGeomLinearSkipped;
    }
    return true;
  }
  if (qi.sign_disc == Sign::kNeg) {
    qi.exact_branch = Branch::kDiscNegative;
    return true;
  }
  const bool a_pos = qi.sign_a == Sign::kPos;
  // The kernel's t0 = (-B - sqrt D)/(2A), t1 = (-B + sqrt D)/(2A).
  const Sign t0 = a_pos ? qi.smaller_vs_eps : qi.larger_vs_eps;
  const Sign t1 = a_pos ? qi.larger_vs_eps : qi.smaller_vs_eps;
  const Candidate c0 = a_pos ? Candidate::kSmaller : Candidate::kLarger;
  const Candidate c1 = a_pos ? Candidate::kLarger : Candidate::kSmaller;
  if (t1 == Sign::kNeg) qi.exact_branch = Branch::kBehind;
  else if (t0 == Sign::kPos) qi.exact_branch = Branch::kNearRoot, qi.kernel_candidate = c0;
  else qi.exact_branch = Branch::kFarRoot, qi.kernel_candidate = c1;
  if (pos(qi.smaller_vs_eps)) qi.truth_candidate = Candidate::kSmaller;
  else if (pos(qi.larger_vs_eps)) qi.truth_candidate = Candidate::kLarger;
  const Candidate k = qi.kernel_candidate, g = qi.truth_candidate;
  if (k == g) return true;
  const bool double_root = qi.sign_disc == Sign::kZero;
  if (double_root && k != Candidate::kNone && g != Candidate::kNone) return true;  // same value
  if (a_pos) {
    // Only possibility: larger root == eps taken, nothing beyond eps.
    if (k == Candidate::kLarger && g == Candidate::kNone) return qi.geometry = Class::kGeomEpsBoundary, true;
  } else {
    if (k == Candidate::kNone && g == Candidate::kLarger)
      return qi.geometry = Class::kGeomNegativeAInsideSkipped, true;
    if (k == Candidate::kLarger && g == Candidate::kSmaller)
      return qi.geometry = Class::kGeomNegativeAFarRoot, true;
    if (k == Candidate::kSmaller && g == Candidate::kNone) return qi.geometry = Class::kGeomEpsBoundary, true;
  }
  qi.geometry = Class::kUnexplained;
  return false;
}

Domain domain_of(const vectors::Vector& v) {
  if (v.num_quads < 0) return Domain::kCountNegative;
  if (v.num_quads > static_cast<std::int32_t>(core::layout::kMaxQuads)) return Domain::kCountAbove50;
  if (v.quads.size() < static_cast<std::size_t>(v.num_quads)) return Domain::kCoeffsMissing;
  auto finite = [](float x) { return (core::bits(x) & core::kExpMask) != core::kExpMask; };
  for (std::size_t k = 0; k < 3; ++k)
    if (!finite(v.ray.origin[k]) || !finite(v.ray.direction[k])) return Domain::kNonFinite;
  // Branch-free over the evaluated coefficients, one flat run of floats (the
  // kernel's buffer, as Vector::input() views it; no early exit, so the
  // compiler vectorises it, and only an OR carries from one float to the
  // next): adding 1 to the exponent field carries into the sign bit exactly
  // when the field is all ones (inf or NaN).
  const std::span<const float> c =
      v.input().coeffs.first(static_cast<std::size_t>(v.num_quads) * core::layout::kCoeffsPerQuad);
  std::uint32_t carry = 0;
  for (const float x : c) carry |= (core::bits(x) & core::kExpMask) + 0x0080'0000U;
  return (carry & 0x8000'0000U) ? Domain::kNonFinite : Domain::kOk;
}

Analysis analyze_impl(const vectors::Vector& v, const Options& opt, bool want_a, bool want_b) {
  Analysis an;
  an.domain = domain_of(v);
  an.exact_kernel.which = Which::kExactKernel;
  an.geometric.which = Which::kGeometric;
  if (an.domain != Domain::kOk) {
    for (Reference* r : {&an.exact_kernel, &an.geometric}) {
      r->defined = false;
      r->words = v.out_init;
      r->words[core::layout::kOutT] = -1.0F;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      r->t = nan, r->point = {nan, nan, nan}, r->normal = {nan, nan, nan};
    }
    return an;
  }
  const double eps = epsilon(opt.profile);
  std::optional<Dy> eps_dy;  // only the exact path needs it (a GMP integer)
  const std::size_t n = static_cast<std::size_t>(v.num_quads);
  std::vector<QuadState> qs(n);
  Tally tally;
  Stage1Lanes lanes;  // stage 1 of every quadric, SIMD (uninitialised: the filter fills it)
  if (!opt.force_exact && n > 0) stage1_lanes(v.quads.front().data(), n, v.ray, &lanes);
  RepeatTable seen;
  for (std::size_t x = 0; x < n; ++x) {
    QuadState& s = qs[x];
    // A repeat of an earlier quadric: its decisions and intervals (not with
    // force_exact, which decides every quadric on its own).
    const std::int32_t first = opt.force_exact ? -1 : seen.find_or_add(v, x);
    if (first >= 0) {
      s = qs[static_cast<std::size_t>(first)];
      s.q = v.quads[x].data();
      ++(s.fast ? tally.quads_fast : tally.quads_exact);
      if (s.fast && s.tight) ++tally.quads_tight;
      continue;
    }
    s.q = v.quads[x].data();
    s.fast = !opt.force_exact && fast_decide(s, lanes.at(x), v.ray, eps);
    if (s.fast) {
      ++tally.quads_fast;
      if (s.tight) ++tally.quads_tight;
    } else {
      ++tally.quads_exact;
      if (!eps_dy) eps_dy = dy_from_double(eps);
      exact_decide(s, v.ray, *eps_dy);
    }
    if (!derive(s.info)) throw std::logic_error("oracle: per-quadric case analysis incomplete");
  }
  if (want_a) fill_reference(Which::kExactKernel, qs, scan(qs, true, v.ray, opt.force_exact, tally), v, opt, an.exact_kernel);
  if (want_b) fill_reference(Which::kGeometric, qs, scan(qs, false, v.ray, opt.force_exact, tally), v, opt, an.geometric);
  tally.flush();
  if (want_a && want_b) {  // reference() returns one reference and drops the rest
    an.quads.reserve(n);
    for (auto& s : qs) an.quads.push_back(s.info);
  }
  return an;
}

}  // namespace detail

double epsilon(const core::Profile& p) {
  return p.eps == core::EpsCompare::kFloat ? static_cast<double>(core::kEpsilonAsFloat) : core::kEpsilon;
}

Analysis analyze(const vectors::Vector& v, const Options& opt) { return detail::analyze_impl(v, opt, true, true); }

Reference reference(const vectors::Vector& v, Which which, const Options& opt) {
  Analysis an = detail::analyze_impl(v, opt, which == Which::kExactKernel, which == Which::kGeometric);
  return which == Which::kExactKernel ? an.exact_kernel : an.geometric;
}

Counters counters() {
  auto& c = detail::cells();
  auto ld = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  return Counters{ld(c.quads_fast),   ld(c.quads_exact),   ld(c.compares_fast), ld(c.compares_exact),
                  ld(c.outputs_fast), ld(c.outputs_exact), ld(c.midpoints_exact),
                  ld(c.hits_fast),    ld(c.hits_exact),    ld(c.quads_tight),   ld(c.outputs_tight),
                  ld(c.hits_tight),   ld(c.fields_fast),   ld(c.fields_exact)};
}

void reset_counters() {
  auto& c = detail::cells();
  for (auto* a : {&c.quads_fast, &c.quads_exact, &c.compares_fast, &c.compares_exact, &c.outputs_fast,
                  &c.outputs_exact, &c.midpoints_exact, &c.hits_fast, &c.hits_exact, &c.quads_tight,
                  &c.outputs_tight, &c.hits_tight, &c.fields_fast, &c.fields_exact})
    a->store(0, std::memory_order_relaxed);
}

}  // namespace quadcheck::oracle
