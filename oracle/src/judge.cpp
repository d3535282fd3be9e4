// quadcheck oracle: metrics and the taxonomy (docs/oracle.md, "Taxonomy").
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>

#include "internal.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::oracle {

const char* domain_name(Domain d) {
  switch (d) {
    case Domain::kOk: return "ok";
    case Domain::kCountNegative: return "num_quads_negative";
    case Domain::kCountAbove50: return "num_quads_above_50";
    case Domain::kCoeffsMissing: return "coefficients_missing";
    case Domain::kNonFinite: return "non_finite_input";
  }
  return "?";
}

const char* sign_name(Sign s) {
  switch (s) {
    case Sign::kNeg: return "neg";
    case Sign::kZero: return "zero";
    case Sign::kPos: return "pos";
    case Sign::kNa: return "n/a";
  }
  return "?";
}

const char* candidate_name(Candidate c) {
  switch (c) {
    case Candidate::kNone: return "none";
    case Candidate::kSmaller: return "smaller_root";
    case Candidate::kLarger: return "larger_root";
    case Candidate::kLinear: return "linear_root";
  }
  return "?";
}

const char* class_name(Class c) {
  switch (c) {
    case Class::kAgreesExactly: return "agrees_exactly";
    case Class::kRoundingOnly: return "rounding_only";
    case Class::kFlipAZero: return "flip_a_zero";
    case Class::kFlipDiscSign: return "flip_disc_sign";
    case Class::kFlipEpsT1: return "flip_eps_t1";
    case Class::kFlipEpsT0: return "flip_eps_t0";
    case Class::kFlipNearest: return "flip_nearest";
    case Class::kFlipCap: return "flip_cap";
    case Class::kOverflowA: return "overflow_a";
    case Class::kOverflowB: return "overflow_b";
    case Class::kOverflowC: return "overflow_c";
    case Class::kOverflowDisc: return "overflow_disc";
    case Class::kOverflowRoot: return "overflow_root";
    case Class::kOverflowHitPoint: return "overflow_hit_point";
    case Class::kOverflowGradient: return "overflow_gradient";
    case Class::kOverflowNorm2: return "overflow_norm2";
    case Class::kGeomLinearSkipped: return "geom_linear_skipped";
    case Class::kGeomNegativeAFarRoot: return "geom_negative_a_far_root";
    case Class::kGeomNegativeAInsideSkipped: return "geom_negative_a_inside_skipped";
    case Class::kGeomEpsBoundary: return "geom_eps_boundary";
    case Class::kGeomBeyondCap: return "geom_beyond_cap";
    case Class::kGeomNormalReversed: return "geom_normal_reversed";
    case Class::kGeomUnnormalisedNormal: return "geom_unnormalised_normal";
    case Class::kDomainCountNegative: return "domain_num_quads_negative";
    case Class::kDomainCountAbove50: return "domain_num_quads_above_50";
    case Class::kDomainCoeffsMissing: return "domain_coefficients_missing";
    case Class::kDomainNonFinite: return "domain_non_finite";
    case Class::kBackendMismatch: return "backend_mismatch";
    case Class::kUnexplained: return "UNEXPLAINED";
  }
  return "?";
}

// ---- Metrics ---------------------------------------------------------------

WordMetric word_metric(float kernel, float reference) {
  WordMetric m;
  const std::uint32_t a = core::bits(kernel), b = core::bits(reference);
  m.nan_kernel = core::is_nan_bits(a);
  m.nan_reference = core::is_nan_bits(b);
  m.ulps = core::ulp_distance(kernel, reference);  // the one rule for +-0 and NaN (core/float_bits.hpp)
  if (m.nan_kernel || m.nan_reference) {
    m.bits = m.ulps == 0 ? 0.0 : 32.0;
    return m;
  }
  m.zero_signs_differ = ((a | b) & ~core::kSignBit) == 0 && a != b;
  m.bits = std::log2(1.0 + static_cast<double>(m.ulps));
  return m;
}

Metrics metrics(const core::Words8& kernel, const Reference& ref) {
  Metrics m;
  const bool hk = core::is_hit(kernel), hr = core::is_hit(ref.words);
  m.hit_agrees = hk == hr;
  m.index_agrees = core::bits(kernel[core::layout::kOutIndex]) == core::bits(ref.words[core::layout::kOutIndex]);
  for (std::size_t k = 0; k < core::layout::kOutWords; ++k) m.words[k] = word_metric(kernel[k], ref.words[k]);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.normal_angle = nan;
  m.normal_length_error = nan;
  if (!(hk && hr)) return m;
  for (std::size_t k = 0; k < 4; ++k) m.max_bits = std::fmax(m.max_bits, m.words[k].bits);
  if (!ref.normal_defined) return m;
  const double kx = kernel[4], ky = kernel[5], kz = kernel[6];
  const double rx = ref.normal[0], ry = ref.normal[1], rz = ref.normal[2];
  const double lk = std::sqrt(kx * kx + ky * ky + kz * kz), lr = std::sqrt(rx * rx + ry * ry + rz * rz);
  if (!std::isfinite(lk) || lk == 0 || !(lr > 0)) return m;
  const double cx = ky * rz - kz * ry, cy = kz * rx - kx * rz, cz = kx * ry - ky * rx;
  m.normal_angle = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), kx * rx + ky * ry + kz * rz);
  m.normal_length_error = lk - lr;
  return m;
}

// ---- Judgement -------------------------------------------------------------

namespace {

// The outcomes of the kernel's tests in order (A == 0, disc < 0, t1 < eps,
// t0 > eps) up to the one that decides the branch.
int outcomes(core::Branch b, bool out[4]) {
  using core::Branch;
  for (int i = 0; i < 4; ++i) out[i] = false;
  switch (b) {
    case Branch::kAZero: out[0] = true; return 1;
    case Branch::kDiscNegative: out[1] = true; return 2;
    case Branch::kBehind: out[2] = true; return 3;
    case Branch::kNearRoot: out[3] = true; return 4;
    case Branch::kFarRoot: return 4;
  }
  return 4;
}

Class flip_of(core::Branch kernel, core::Branch exact) {
  if (kernel == exact) return Class::kAgreesExactly;
  bool a[4], b[4];
  const int na = outcomes(kernel, a), nb = outcomes(exact, b);
  const int n = na < nb ? na : nb;
  for (int i = 0; i < n; ++i) {
    if (a[i] != b[i]) {
      static constexpr Class kTest[4] = {Class::kFlipAZero, Class::kFlipDiscSign, Class::kFlipEpsT1,
                                         Class::kFlipEpsT0};
      return kTest[i];
    }
  }
  return Class::kUnexplained;
}

std::string fmt(const char* f, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

// ---- Overflow and invalid operations (Class::kOverflow*) ----------------------

bool finite(float x) { return std::isfinite(x); }

struct NonFinite {
  Class cls = Class::kAgreesExactly;  // kAgreesExactly: none
  std::string what;                   // the first operation, with its value
};

// The first inf or NaN among a quadric's float values on the path to a
// decision: `test` is the kernel's test whose outcome matters (0 A == 0,
// 1 disc < 0, 2 t1 < eps, 3 t0 > eps), or -1 for the value the quadric leaves
// in t_finals (its branch's tests and the root it keeps).
NonFinite quad_nonfinite(const core::QuadTrace& q, int test) {
  using core::Branch;
  auto op = [](Class c, const char* what, float v) { return NonFinite{c, fmt("%s = %a", what, static_cast<double>(v))}; };
  if (!finite(q.A)) return op(Class::kOverflowA, "A (sum of coefficient x direction products)", q.A);
  if (test == 0 || (test < 0 && q.branch == Branch::kAZero)) return {};
  if (!finite(q.B)) return op(Class::kOverflowB, "B (2 x sum of coefficient x origin x direction products)", q.B);
  if (!finite(q.C)) return op(Class::kOverflowC, "C (sum of coefficient x origin products)", q.C);
  if (!finite(q.disc)) {
    const float bb = q.B * q.B, ac = 4.0F * q.A * q.C;
    const char* first = !finite(bb) ? "B*B" : !finite(ac) ? "4*A*C" : "B*B - 4*A*C";
    NonFinite r = op(Class::kOverflowDisc, "disc = B*B - 4*A*C", q.disc);
    r.what += fmt(" (first non-finite: %s)", first);
    return r;
  }
  if (test == 1 || (test < 0 && q.branch == Branch::kDiscNegative)) return {};
  const bool t1_matters = test == 2 || (test < 0 && q.branch != Branch::kNearRoot);
  const bool t0_matters = test == 3 || (test < 0 && q.branch == Branch::kNearRoot);
  if (t1_matters && !finite(q.t1)) return op(Class::kOverflowRoot, "t1 = (-B + sqrt(disc)) / (2*A)", q.t1);
  if (t0_matters && !finite(q.t0)) return op(Class::kOverflowRoot, "t0 = (-B - sqrt(disc)) / (2*A)", q.t0);
  return {};
}

// The first inf or NaN in the kernel's hit: point, gradient, |n|^2.
NonFinite hit_nonfinite(const core::Trace& tr) {
  static const char* kP[3] = {"point x = ox + t*dx", "point y = oy + t*dy", "point z = oz + t*dz"};
  static const char* kN[3] = {"gradient n_x", "gradient n_y", "gradient n_z"};
  if (tr.index < 0) return {};
  for (std::size_t k = 0; k < 3; ++k)
    if (!finite(tr.point[k])) return {Class::kOverflowHitPoint, fmt("%s = %a", kP[k], static_cast<double>(tr.point[k]))};
  for (std::size_t k = 0; k < 3; ++k)
    if (!finite(tr.gradient[k])) return {Class::kOverflowGradient, fmt("%s = %a", kN[k], static_cast<double>(tr.gradient[k]))};
  if (!finite(tr.norm2)) return {Class::kOverflowNorm2, fmt("|n|^2 = n_x^2 + n_y^2 + n_z^2 = %a", static_cast<double>(tr.norm2))};
  return {};
}

// The kernel's test index of a flip class (-1 for the others).
int flip_test(Class c) {
  switch (c) {
    case Class::kFlipAZero: return 0;
    case Class::kFlipDiscSign: return 1;
    case Class::kFlipEpsT1: return 2;
    case Class::kFlipEpsT0: return 3;
    default: return -1;
  }
}

// Why |n|^2 put the kernel's normal outside the unit length: its class.
std::string norm2_cause(const core::Trace& tr, const core::Profile& p) {
  const float n2 = tr.norm2;
  const std::uint32_t u = core::bits(n2);
  const bool grad_finite = finite(tr.gradient[0]) && finite(tr.gradient[1]) && finite(tr.gradient[2]);
  std::string c;
  if (!grad_finite) c = "infinite (the gradient is not finite)";
  else if (core::is_nan_bits(u)) c = "NaN";
  else if ((u & ~core::kSignBit) == core::kExpMask) c = "overflowed (finite gradient, infinite sum of squares)";
  else if ((u & ~core::kSignBit) == 0) c = "zero (the squares of the gradient underflowed or the gradient is zero)";
  else if (core::is_subnormal_bits(u)) c = "subnormal";
  else if ((u & core::kExpMask) == 0x0080'0000u && p.sub == core::Subnormals::kFlushToZero)
    c = "in the lowest normal binade, whose half is flushed to zero inside the inverse square root";
  else c = "normal (the inverse square root's accurate range)";
  return fmt("kernel |n|^2 = %a: %s", static_cast<double>(n2), c.c_str());
}

// | |n| - 1 | of a reference's normal words, as doubles.
double length_error(const core::Words8& w) {
  const double x = w[core::layout::kOutNormal], y = w[core::layout::kOutNormal + 1], z = w[core::layout::kOutNormal + 2];
  return std::fabs(std::sqrt(x * x + y * y + z * z) - 1.0);
}

bool same_value(const QuadInfo& q, Candidate a, Candidate b) {
  if (a == b) return true;
  const bool roots = (a == Candidate::kSmaller || a == Candidate::kLarger) &&
                     (b == Candidate::kSmaller || b == Candidate::kLarger);
  return roots && q.sign_disc == Sign::kZero;
}

Class domain_class(Domain d) {
  switch (d) {
    case Domain::kCountNegative: return Class::kDomainCountNegative;
    case Domain::kCountAbove50: return Class::kDomainCountAbove50;
    case Domain::kCoeffsMissing: return Class::kDomainCoeffsMissing;
    case Domain::kNonFinite: return Class::kDomainNonFinite;
    case Domain::kOk: break;
  }
  return Class::kUnexplained;
}


// error / bound: 0 when the error is 0 or the bound infinite, +inf when the
// bound is 0 and the error is not; NaN when the field is not defined.
double ratio_of(const FieldCheck& f) {
  if (!f.defined) return std::numeric_limits<double>::quiet_NaN();
  if (f.observed == 0) return 0.0;
  if (f.bound == std::numeric_limits<double>::infinity()) return 0.0;
  if (f.bound == 0) return std::numeric_limits<double>::infinity();
  return f.observed / f.bound;
}


// The bound beside the measured error (Judgement::bound_*).
void attach_bound(Judgement& j, const vectors::Vector& v, const core::Trace& tr, const Options& opt,
                  bool oracle_backend) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  j.ratio_t = j.worst_ratio = nan;
  j.ratio_point = j.ratio_normal = {nan, nan, nan};
  if (j.domain != Domain::kOk) {
    j.bound_reason = "outside the kernel's domain";
    return;
  }
  if (oracle_backend) {
    j.bound_reason = "oracle backend: its words are reference (a), not the core model's";
    return;
  }
  if (!j.backend_matches_model) {
    j.bound_reason = "backend_mismatch: the result's words are not the core model's under profile " +
                     core::profile_name(opt.profile) + ", so the model's bound says nothing about them";
    return;
  }
  j.bounds = bound(v, tr, opt.profile, opt.bound_method);
  if (!j.bounds.defined) {
    j.bound_reason = "no bound (the trace's status is not ok)";
    return;
  }
  j.bound_applies = true;
  if (tr.index >= 0)
    j.hit_errors = opt.force_exact ? check_hit(v, tr, opt.profile, j.bounds, j.exact_kernel)
                                   : check_hit_certified(v, tr, opt.profile, j.bounds, j.exact_kernel);
  std::string why;
  if (j.hit_errors.same_hit) {
    const HitCheck& h = j.hit_errors;
    j.ratio_t = ratio_of(h.t);
    for (std::size_t k = 0; k < 3; ++k) j.ratio_point[k] = ratio_of(h.point[k]), j.ratio_normal[k] = ratio_of(h.normal[k]);
    double w = 0;
    auto take = [&](double r, const FieldCheck& f, Field field, int k) {
      if (r == r) w = std::fmax(w, r);
      if ((f.defined && !f.within) || r > 1)
        why += fmt("%s%s%s: error %.17g > bound %.17g", why.empty() ? "" : "; ", field_name(field),
                   k < 0 ? "" : fmt("[%d]", k).c_str(), f.observed, f.bound);
    };
    take(j.ratio_t, h.t, Field::kT, -1);
    for (int k = 0; k < 3; ++k) take(j.ratio_point[k], h.point[k], Field::kPoint, k);
    for (int k = 0; k < 3; ++k) take(j.ratio_normal[k], h.normal[k], Field::kNormal, k);
    j.worst_ratio = w;
  }
  if (!flip_flagged(j, j.bounds)) {
    why += fmt("%s%s at quadric %d not flagged at risk (%s)", why.empty() ? "" : "; ", class_name(j.rounding),
               static_cast<int>(j.flip_quad), j.bounds.describe().c_str());
  }
  if (!why.empty()) {
    j.bound_bug = true;
    j.bound_bug_reason = "BOUND BUG: " + why;
  }
}

}  // namespace

// ---- Flips and their flags (oracle.hpp) ---------------------------------------

bool is_overflow(Class c) {
  return c == Class::kOverflowA || c == Class::kOverflowB || c == Class::kOverflowC || c == Class::kOverflowDisc ||
         c == Class::kOverflowRoot || c == Class::kOverflowHitPoint || c == Class::kOverflowGradient ||
         c == Class::kOverflowNorm2;
}

bool is_flip(Class c) {
  return c == Class::kFlipAZero || c == Class::kFlipDiscSign || c == Class::kFlipEpsT1 || c == Class::kFlipEpsT0 ||
         c == Class::kFlipNearest || c == Class::kFlipCap;
}

bool quad_flagged(Class flip, const QuadBounds& q) {
  switch (flip) {
    case Class::kFlipAZero: return q.at_risk_a_zero;
    case Class::kFlipDiscSign: return q.at_risk_disc_sign;
    case Class::kFlipEpsT1: return q.at_risk_t1_eps;
    case Class::kFlipEpsT0: return q.at_risk_t0_eps;
    default: return false;
  }
}

bool flip_flagged(const Judgement& j, const VectorBounds& b) {
  switch (j.rounding) {
    case Class::kFlipAZero:
    case Class::kFlipDiscSign:
    case Class::kFlipEpsT1:
    case Class::kFlipEpsT0:
      return j.flip_quad >= 0 && static_cast<std::size_t>(j.flip_quad) < b.quads.size() &&
             quad_flagged(j.rounding, b.quads[static_cast<std::size_t>(j.flip_quad)]);
    case Class::kFlipNearest: return b.at_risk_nearest || b.at_risk_cap;
    case Class::kFlipCap: return b.at_risk_cap;
    default: return true;
  }
}

Judgement judge(const vectors::Vector& v, const vectors::Result& res, const Options& opt) {
  core::Trace tr;
  const core::Output model = core::evaluate(v.input(), opt.profile, &tr);
  return judge(v, res, opt, model, tr);
}

Judgement judge(const vectors::Vector& v, const vectors::Result& res, const Options& opt, const core::Output& model,
                const core::Trace& tr) {
  Judgement j;
  Analysis an = analyze(v, opt);
  j.domain = an.domain;
  j.exact_kernel = an.exact_kernel;
  j.geometric = an.geometric;
  j.quads = std::move(an.quads);

  using core::same_words;
  // The backend "oracle" (`eval --backend oracle`) writes reference (a) as its
  // words and (b) as its `geometric` words: those are its model.
  const bool oracle_backend = res.backend == kOracleBackend;
  j.backend_matches_model =
      model.status == res.status &&
      (oracle_backend ? same_words(res.words, j.exact_kernel.words) &&
                            (!res.geometric || same_words(*res.geometric, j.geometric.words))
                      : same_words(res.words, model.words));
  j.vs_exact = metrics(res.words, j.exact_kernel);
  j.vs_geometric = metrics(res.words, j.geometric);

  if (j.domain != Domain::kOk) {
    j.cls = j.rounding = j.geometry = domain_class(j.domain);
    j.explanation = fmt("outside the kernel's defined domain: %s (num_quads %d)", domain_name(j.domain),
                        static_cast<int>(v.num_quads));
    attach_bound(j, v, tr, opt, oracle_backend);
    return j;
  }
  j.kernel_index = tr.index;
  const std::size_t n = j.quads.size();
  for (std::size_t x = 0; x < n; ++x) {
    QuadInfo& q = j.quads[x];
    q.kernel_branch = tr.quads[x].branch;
    q.flip = flip_of(q.kernel_branch, q.exact_branch);
  }

  // (a) vs (b).
  const Reference& a = j.exact_kernel;
  const Reference& b = j.geometric;
  auto at = [&](std::int32_t i) -> const QuadInfo& { return j.quads[static_cast<std::size_t>(i)]; };
  const bool same_hit = a.index == b.index && (a.index < 0 || same_value(at(a.index), a.candidate, b.candidate));
  if (same_hit) {
    const bool reversed = a.index >= 0 && a.normal_defined && opt.profile.read == core::InvSqrtRead::kLp64 &&
                          (opt.profile.beyond & 1u) != 0;
    // Not !(<=): a NaN length error is unnormalised too.
    const bool unnormalised = a.index >= 0 && a.normal_defined && !(length_error(a.words) <= kNormalLengthTolerance);
    j.geometry = unnormalised ? Class::kGeomUnnormalisedNormal
                 : reversed   ? Class::kGeomNormalReversed
                              : Class::kAgreesExactly;
    j.geometry_quad = unnormalised || reversed ? a.index : -1;
  } else if (b.index >= 0 && at(b.index).geometry != Class::kAgreesExactly) {
    j.geometry = at(b.index).geometry, j.geometry_quad = b.index;
  } else if (a.index >= 0 && at(a.index).geometry != Class::kAgreesExactly) {
    j.geometry = at(a.index).geometry, j.geometry_quad = a.index;
  } else if (b.index >= 0 && b.t >= kCap * (1 - 0x1p-30)) {
    // The truth's winner is one the kernel keeps too (same candidate), so the
    // scan dropped it: t >= 1000000.125 (the only remaining case).
    j.geometry = Class::kGeomBeyondCap, j.geometry_quad = b.index;
  } else {
    j.geometry = Class::kUnexplained;
  }

  // kernel vs (a).
  if (!j.backend_matches_model) {
    j.rounding = Class::kBackendMismatch;
  } else {
    const bool equal = same_words(res.words, a.words);
    const std::int32_t fi = tr.index, ai = a.index;
    if (equal) {
      j.rounding = Class::kAgreesExactly;
    } else if (fi == ai) {
      if (ai >= 0 && at(ai).flip != Class::kAgreesExactly) j.rounding = at(ai).flip, j.flip_quad = ai;
      else j.rounding = Class::kRoundingOnly;
    } else if (fi >= 0 && at(fi).flip != Class::kAgreesExactly) {
      j.rounding = at(fi).flip, j.flip_quad = fi;
    } else if (ai >= 0 && at(ai).flip != Class::kAgreesExactly) {
      j.rounding = at(ai).flip, j.flip_quad = ai;
    } else {
      j.rounding = (fi < 0 || ai < 0) ? Class::kFlipCap : Class::kFlipNearest;
      j.flip_quad = fi >= 0 ? fi : ai;
    }
  }

  // Overflow or invalid operations from finite inputs (the domain has none):
  // the first inf or NaN on the path of the divergence, instead of the flip
  // or rounding it caused. A flip's path is its test's operands; otherwise
  // the kernel's winner (values and hit), then (a)'s winner.
  NonFinite overflow;
  std::int32_t overflow_quad = -1;
  if (j.backend_matches_model && j.rounding != Class::kAgreesExactly && j.rounding != Class::kUnexplained) {
    auto try_quad = [&](std::int32_t x, int test) {
      if (overflow.cls != Class::kAgreesExactly || x < 0) return;
      overflow = quad_nonfinite(tr.quads[static_cast<std::size_t>(x)], test);
      if (overflow.cls != Class::kAgreesExactly) overflow_quad = x;
    };
    if (flip_test(j.rounding) >= 0) {
      try_quad(j.flip_quad, flip_test(j.rounding));
    } else {
      try_quad(tr.index, -1);
      if (overflow.cls == Class::kAgreesExactly) overflow = hit_nonfinite(tr), overflow_quad = tr.index;
      try_quad(a.index, -1);
    }
    if (overflow.cls != Class::kAgreesExactly) {
      j.rounding = overflow.cls;
      j.flip_quad = overflow_quad;
    }
  }

  if (!j.backend_matches_model) j.cls = Class::kBackendMismatch;
  else if (j.geometry != Class::kAgreesExactly) j.cls = j.geometry;
  else j.cls = j.rounding;
  if (j.rounding == Class::kUnexplained) j.cls = Class::kUnexplained;
  if (j.geometry == Class::kUnexplained) j.cls = Class::kUnexplained;

  // A sentence with the numbers.
  std::string s;
  if (j.cls == Class::kBackendMismatch) {
    s = oracle_backend ? "the oracle backend's words differ from the references under profile " +
                             core::profile_name(opt.profile)
                       : "the backend's words differ from the core model under profile " +
                             core::profile_name(opt.profile);
  }
  if (j.geometry == Class::kGeomUnnormalisedNormal) {
    if (!s.empty()) s += "; ";
    s += fmt("kernel algorithm vs geometry (%s) at quadric %d: the exact-arithmetic kernel's normal has length "
             "error %.6g (tolerance %.6g); %s",
             class_name(j.geometry), j.geometry_quad, length_error(a.words), kNormalLengthTolerance,
             tr.index == a.index ? norm2_cause(tr, opt.profile).c_str()
             : std::isfinite(length_error(a.words))
                 ? "the kernel's hit is another quadric's"
                 : "the exact |n|^2 overflowed the float range (its normal words are not finite); the kernel's hit "
                   "is another quadric's");
  } else if (j.geometry != Class::kAgreesExactly && j.geometry != Class::kUnexplained) {
    const QuadInfo& q = at(j.geometry_quad);
    if (!s.empty()) s += "; ";
    s += fmt("kernel algorithm vs geometry (%s) at quadric %d: kernel takes %s, truth %s (A ~ %.6g); "
             "exact kernel t = %.9g, truth t = %.9g",
             class_name(j.geometry), j.geometry_quad, candidate_name(q.kernel_candidate),
             candidate_name(q.truth_candidate), q.A, a.t, b.t);
  }
  if (j.backend_matches_model) {
    if (!s.empty()) s += "; ";
    if (j.rounding == Class::kAgreesExactly) {
      s += "kernel words identical to the exact-arithmetic kernel";
    } else if (j.rounding == Class::kRoundingOnly) {
      s += fmt("same decisions and index as exact arithmetic; rounding: t %" PRIu64 " ulp, point %" PRIu64
               "/%" PRIu64 "/%" PRIu64 " ulp (max %.2f bits), normal angle %.3g rad",
               j.vs_exact.words[0].ulps, j.vs_exact.words[1].ulps, j.vs_exact.words[2].ulps,
               j.vs_exact.words[3].ulps, j.vs_exact.max_bits, j.vs_exact.normal_angle);
    } else if (is_overflow(j.rounding)) {
      s += fmt("float overflow/invalid from finite inputs (%s) at quadric %d: %s; float branch %s, exact %s; "
               "kernel index %d, exact %d",
               class_name(j.rounding), j.flip_quad, overflow.what.c_str(),
               core::branch_name(at(j.flip_quad).kernel_branch), core::branch_name(at(j.flip_quad).exact_branch),
               static_cast<int>(tr.index), static_cast<int>(a.index));
    } else if (j.flip_quad >= 0) {
      const QuadInfo& q = at(j.flip_quad);
      const core::QuadTrace& t = tr.quads[static_cast<std::size_t>(j.flip_quad)];
      s += fmt("decision flipped by rounding (%s) at quadric %d: float branch %s, exact %s; float A=%a B=%a "
               "C=%a disc=%a t0=%a t1=%a; exact A~%.9g disc~%.9g (+-%.2g)",
               class_name(j.rounding), j.flip_quad, core::branch_name(q.kernel_branch),
               core::branch_name(q.exact_branch), static_cast<double>(t.A), static_cast<double>(t.B),
               static_cast<double>(t.C), static_cast<double>(t.disc), static_cast<double>(t.t0),
               static_cast<double>(t.t1), q.A, q.disc, q.disc_err);
    } else {
      s += "UNEXPLAINED";
    }
  }
  j.explanation = s;
  attach_bound(j, v, tr, opt, oracle_backend);
  return j;
}

}  // namespace quadcheck::oracle
