// Invariances of the geometric truth (oracle reference (b)) and where the
// kernel's own answer (core::evaluate) shares them. docs/properties.md.
#include <numeric>

#include "quadcheck/oracle/oracle.hpp"
#include "support.hpp"

namespace qo = quadcheck::oracle;
using namespace quadcheck;
using namespace quadcheck::proptest;

namespace {

qo::Reference truth(const qv::Vector& v) { return qo::reference(v, qo::Which::kGeometric); }

rc::Gen<qv::Vector> gen_finite_vector() {
  return rc::gen::oneOf(gen_int_vector(4), gen_family_vector(finite_ray_kinds()));
}

void log_ref(const char* what, const qo::Reference& r) {
  RC_LOG() << what << ": defined=" << r.defined << " index=" << r.index << " words=" << words_hex(r.words) << "\n";
}

bool same_words(const core::Words8& a, const core::Words8& b, std::size_t from, std::size_t to) {
  return core::same_words(std::span<const float>(a).subspan(from, to - from),
                          std::span<const float>(b).subspan(from, to - from));
}

// The unit normal (words 4-6) after scaling the quadric by a factor: the
// same, negated on a hit when the factor is negative (a zero of either sign
// and any NaN count as equal).
void assert_normal_scaled(const qo::Reference& a, const qo::Reference& b, bool negated) {
  for (std::size_t c = 4; c < 7; ++c) {
    const float want = (negated && a.index >= 0) ? core::negate(a.words[c]) : a.words[c];
    if (core::is_nan(want)) RC_ASSERT(core::is_nan(b.words[c]));
    else RC_ASSERT(core::bits(want) == core::bits(b.words[c]) || (want == 0 && b.words[c] == 0));
  }
}

}  // namespace

// ---- Scaling all ten coefficients ------------------------------------------------

// Power-of-two factors, either sign: t, point and index identical; the normal
// (in the coefficients' sign convention) identical or negated.
QC_PROP(GeometricTruth, InvariantUnderPowerOfTwoCoefficientScaling, 3000, ()) {
  const qv::Vector v = *gen_finite_vector();
  const int k = *rc::gen::inRange(-60, 61);
  const bool negative = *rc::gen::arbitrary<bool>();
  const double f = std::ldexp(negative ? -1.0 : 1.0, k);
  qv::Vector w = v;
  RC_PRE(scale_coefficients_exactly(w, f));
  RC_LOG() << "factor " << std::hexfloat << f << "\n";
  const qo::Reference a = truth(v), b = truth(w);
  log_ref("original", a);
  log_ref("scaled", b);
  RC_ASSERT(a.defined == b.defined);
  RC_ASSERT(a.index == b.index);
  RC_ASSERT(same_words(a.words, b.words, 0, 4));
  RC_ASSERT(core::bits(a.words[7]) == core::bits(b.words[7]));
  assert_normal_scaled(a, b, negative);
}

// General factors (3, -5, 0.75, ...) where every scaled coefficient is exact.
QC_PROP(GeometricTruth, InvariantUnderExactGeneralScaling, 2000, ()) {
  const qv::Vector v = *gen_int_vector(3);
  const int odd = *rc::gen::element(3, 5, 7, -3, -5, 9, 11, -1);
  const int k = *rc::gen::inRange(-4, 5);
  const double f = std::ldexp(static_cast<double>(odd), k);
  qv::Vector w = v;
  RC_PRE(scale_coefficients_exactly(w, f));
  RC_LOG() << "factor " << std::hexfloat << f << "\n";
  const qo::Reference a = truth(v), b = truth(w);
  log_ref("original", a);
  log_ref("scaled", b);
  RC_ASSERT(a.index == b.index);
  RC_ASSERT(same_words(a.words, b.words, 0, 4));
  assert_normal_scaled(a, b, f < 0);
}

namespace {

// The k (within -100..100) for which v's coefficients times 2^k keep what
// the guard below asks: every input word in [2^-40, 2^40] (inputs_moderate)
// and every traced value in [2^-60, 2^60] or 0 (both_in_normal_range). Under
// the scaling A, B, C, sqrt(disc) and the gradient scale by 2^k, disc and
// |n|^2 by 4^k, the roots, t, the point and the output words not at all.
// Empty (lo > hi) when no k fits.
std::pair<int, int> moderate_scalings(const qv::Vector& v, const core::Trace& t, const core::Output& o) {
  int lo = -100, hi = 100;
  // |x| * 2^(s k) within [2^emin, 2^emax], for |x| in [2^e, 2^(e+1)).
  auto fit = [&](float x, int s, int emin, int emax) {
    if (x == 0) return;
    if (!std::isfinite(x)) {
      lo = 1, hi = 0;
      return;
    }
    const int e = std::ilogb(x);
    if (s == 0) {
      if (e < emin || e + 1 > emax) lo = 1, hi = 0;
      return;
    }
    lo = std::max(lo, static_cast<int>(std::ceil(static_cast<double>(emin - e) / s)));
    hi = std::min(hi, static_cast<int>(std::floor(static_cast<double>(emax - e - 1) / s)));
  };
  for (float x : v.ray.origin) fit(x, 0, -40, 40);
  for (float x : v.ray.direction) fit(x, 0, -40, 40);
  for (const auto& q : v.quads)
    for (float x : q) fit(x, 1, -40, 40);
  for (std::size_t x = 0; x < static_cast<std::size_t>(t.evaluated); ++x) {
    const auto& q = t.quads[x];
    for (float y : {q.A, q.B, q.C, q.ds}) fit(y, 1, -60, 60);
    fit(q.disc, 2, -60, 60);
    fit(q.t0, 0, -60, 60);
    fit(q.t1, 0, -60, 60);
  }
  if (t.index >= 0) {
    for (std::size_t k = 0; k < 3; ++k) fit(t.point[k], 0, -60, 60), fit(t.gradient[k], 1, -60, 60);
    fit(t.norm2, 2, -60, 60);
    for (std::size_t k = 0; k < 8; ++k) fit(o.words[k], 0, -60, 60);
  }
  return {lo, hi};
}

}  // namespace

// The kernel: bit-exact invariant under positive power-of-two factors as long
// as no intermediate of either run leaves the normal range (every rounding
// then commutes with the scaling, and the inverse square root's bit trick
// shifts its exponent by exactly -k for norm2 scaled by 4^k). The factor is
// drawn from the range where the guard holds (moderate_scalings), so nearly
// every case asserts; a case where the guard fails anyway is discarded.
// Unguarded: any k in -100..100, always asserted.
QC_PROP_PRE(KernelModel, InvariantUnderPositivePowerOfTwoScaling, 3000, 1, ()) {
  const qv::Vector v = *gen_finite_vector();
  core::Trace ta, tb;
  const core::Output a = run(v, &ta);
  auto [lo, hi] = unguarded() ? std::pair<int, int>{-100, 100} : moderate_scalings(v, ta, a);
  RC_PRE(lo <= hi);
  const int k = *rc::gen::inRange(lo, hi + 1);
  qv::Vector w = v;
  RC_PRE(scale_coefficients_exactly(w, std::ldexp(1.0, k)));
  const core::Output b = run(w, &tb);
  RC_LOG() << "k=" << k << "\noriginal " << words_hex(a.words) << "\nscaled   " << words_hex(b.words) << "\n";
  const bool guard = both_in_normal_range(ta, a, tb, b) && inputs_moderate(v) && inputs_moderate(w);
  RC_PRE(guard || unguarded());
  for (std::size_t c = 0; c < 8; ++c) RC_ASSERT(core::bits(a.words[c]) == core::bits(b.words[c]));
}

// ---- Reordering the quadrics -------------------------------------------------------

namespace {

// A vector with 2..6 quadrics, some exact duplicates or 2^k-scaled copies (the
// same surface: exact ties), and a permutation of them.
struct Reordered {
  qv::Vector v, w;
  std::vector<std::size_t> perm;  // w.quads[j] = v.quads[perm[j]]
};

rc::Gen<Reordered> gen_reordered() {
  return rc::gen::exec([] {
    qv::Vector v = *rc::gen::oneOf(gen_int_vector(4), gen_family_vector(finite_ray_kinds(), 4));
    const int copies = *rc::gen::inRange(0, 3);
    for (int c = 0; c < copies; ++c) {
      const auto src = *rc::gen::inRange<std::size_t>(0, v.quads.size());
      qv::Vector one = v;
      one.quads = {v.quads[src]};
      if (*rc::gen::arbitrary<bool>()) scale_coefficients_exactly(one, 2.0);
      v.quads.push_back(one.quads[0]);
    }
    v.num_quads = static_cast<std::int32_t>(v.quads.size());
    const auto keys = *rc::gen::container<std::vector<std::uint32_t>>(v.quads.size(), rc::gen::arbitrary<std::uint32_t>());
    Reordered r;
    r.v = v;
    r.perm.resize(v.quads.size());
    std::iota(r.perm.begin(), r.perm.end(), std::size_t{0});
    std::stable_sort(r.perm.begin(), r.perm.end(), [&](std::size_t x, std::size_t y) { return keys[x] < keys[y]; });
    r.w = v;
    for (std::size_t j = 0; j < r.perm.size(); ++j) r.w.quads[j] = v.quads[r.perm[j]];
    return r;
  });
}

}  // namespace

// The truth's t and point are order-free; the winner is a quadric hit at the
// same t; when every quadric hit at that t is an identical copy, the winner is
// the lowest new index among them (docs/oracle.md: first index on ties) and
// the normal is unchanged.
QC_PROP(GeometricTruth, InvariantUnderReordering, 2000, ()) {
  const Reordered r = *gen_reordered();
  RC_LOG() << "permuted: " << qv::format_vector_line(r.w) << "\n";
  const qo::Reference a = truth(r.v), b = truth(r.w);
  log_ref("original", a);
  log_ref("permuted", b);
  RC_ASSERT(a.defined == b.defined);
  RC_ASSERT((a.index >= 0) == (b.index >= 0));
  RC_ASSERT(same_words(a.words, b.words, 0, 4));
  if (a.index < 0) return;
  // Quadrics that alone give the winner's t word.
  std::vector<std::size_t> tied;
  for (std::size_t q = 0; q < r.v.quads.size(); ++q) {
    qv::Vector one = r.v;
    one.quads = {r.v.quads[q]};
    one.num_quads = 1;
    const qo::Reference s = truth(one);
    if (s.index == 0 && core::bits(s.words[0]) == core::bits(a.words[0])) tied.push_back(q);
  }
  const std::size_t winner = r.perm[static_cast<std::size_t>(b.index)];
  RC_ASSERT(std::find(tied.begin(), tied.end(), winner) != tied.end());
  bool identical = true;
  for (std::size_t q : tied)
    for (std::size_t c = 0; c < 10; ++c)
      if (core::bits(r.v.quads[q][c]) != core::bits(r.v.quads[tied[0]][c])) identical = false;
  RC_CLASSIFY(tied.size() > 1, "tie");
  if (!identical) return;
  std::size_t lowest = r.perm.size();
  for (std::size_t j = 0; j < r.perm.size(); ++j)
    if (std::find(tied.begin(), tied.end(), r.perm[j]) != tied.end()) lowest = std::min(lowest, j);
  RC_ASSERT(static_cast<std::size_t>(b.index) == lowest);
  RC_ASSERT(same_words(a.words, b.words, 4, 7));
}

// The kernel: t and point words are order-free (the minimum of the same float
// candidates); index and normal follow unless two quadrics give the same
// float candidate (a float tie: the first in the new order wins).
QC_PROP(KernelModel, ReorderingKeepsTAndPoint, 3000, ()) {
  const Reordered r = *gen_reordered();
  core::Trace ta, tb;
  const core::Output a = run(r.v, &ta), b = run(r.w, &tb);
  RC_LOG() << "original " << words_hex(a.words) << "\npermuted " << words_hex(b.words) << "\n";
  RC_ASSERT(same_words(a.words, b.words, 0, 4));
  if (ta.index < 0) return;
  int same_candidate = 0;
  for (std::int32_t x = 0; x < ta.evaluated; ++x)
    if (core::bits(ta.quads[static_cast<std::size_t>(x)].t_final) == core::bits(ta.t_final)) ++same_candidate;
  RC_CLASSIFY(same_candidate > 1, "float tie");
  if (same_candidate > 1 && !unguarded()) return;
  RC_ASSERT(r.perm[static_cast<std::size_t>(tb.index)] == static_cast<std::size_t>(ta.index));
  RC_ASSERT(same_words(a.words, b.words, 4, 7));
}

// ---- Translating ray and quadric together --------------------------------------

namespace {

// q'(p) = q(p - T): the quadratic block is unchanged, (d,g,i)' = (d,g,i) - B T,
// j' = j - 2 (d,g,i).T + T^T B T; exact for small integers.
bool translate_exactly(qv::Vector& v, const std::array<int, 3>& t) {
  for (auto& q : v.quads) {
    const double B[3][3] = {{q[0], q[1], q[2]}, {q[1], q[4], q[5]}, {q[2], q[5], q[7]}};
    const double l[3] = {q[3], q[6], q[8]};
    double BT[3], lin[3];
    double tBt = 0, lt = 0;
    for (int r = 0; r < 3; ++r) {
      BT[r] = B[r][0] * t[0] + B[r][1] * t[1] + B[r][2] * t[2];
      lin[r] = l[r] - BT[r];
      tBt += t[static_cast<std::size_t>(r)] * BT[r];
      lt += l[r] * t[static_cast<std::size_t>(r)];
    }
    const double j = q[9] - 2 * lt + tBt;
    const double out[4] = {lin[0], lin[1], lin[2], j};
    for (double x : out)
      if (std::fabs(x) >= 0x1p24 || x != std::floor(x)) return false;
    q[3] = static_cast<float>(lin[0]);
    q[6] = static_cast<float>(lin[1]);
    q[8] = static_cast<float>(lin[2]);
    q[9] = static_cast<float>(j);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const double o = static_cast<double>(v.ray.origin[k]) + t[k];
    if (static_cast<double>(static_cast<float>(o)) != o) return false;
    v.ray.origin[k] = static_cast<float>(o);
  }
  return true;
}

}  // namespace

QC_PROP(GeometricTruth, InvariantUnderTranslation, 2000, ()) {
  const qv::Vector v = *gen_int_vector(3);
  const auto tv = *rc::gen::container<std::vector<int>>(3, rc::gen::inRange(-8, 9));
  const std::array<int, 3> t{tv[0], tv[1], tv[2]};
  qv::Vector w = v;
  RC_PRE(translate_exactly(w, t));
  RC_LOG() << "translated: " << qv::format_vector_line(w) << "\n";
  const qo::Reference a = truth(v), b = truth(w);
  log_ref("original", a);
  log_ref("translated", b);
  RC_ASSERT(a.index == b.index);
  RC_ASSERT(core::bits(a.words[0]) == core::bits(b.words[0]));
  if (a.index < 0) return;
  RC_ASSERT(same_words(a.words, b.words, 4, 8));
  for (std::size_t k = 0; k < 3; ++k) {  // point' = point + T, each rounded once
    const double want = a.point[k] + t[k];
    const float got = b.words[1 + k];
    const double ulp = std::fabs(static_cast<double>(core::step_ulps(got, 1)) - static_cast<double>(got));
    RC_ASSERT(std::fabs(static_cast<double>(got) - want) <= ulp + 1e-300);
  }
}

// The kernel is not translation-invariant: B and C are rounded differently
// (QUADCHECK_PROP_UNGUARDED=1 asserts that t never changes, which is how the
// search finds the regression vector in regressions_test.cpp). What holds:
// translating ray and quadric together leaves the polynomial in t the same,
// so wherever the kernel's A, B and C of every quadric come out bit-identical
// in both runs, t and the index do too (everything after A, B, C depends on
// them and the epsilon only). The small-integer vectors make A, B and C exact
// in nearly every case; the others are discarded.
QC_PROP_PRE(KernelModel, TranslationChangesOnlyByRounding, 2000, 1, ()) {
  const qv::Vector v = *gen_int_vector(2);
  const auto tv = *rc::gen::container<std::vector<int>>(3, rc::gen::inRange(-8, 9));
  qv::Vector w = v;
  RC_PRE(translate_exactly(w, {tv[0], tv[1], tv[2]}));
  core::Trace ta, tb;
  const core::Output a = run(v, &ta), b = run(w, &tb);
  RC_LOG() << "translated: " << qv::format_vector_line(w) << "\noriginal " << words_hex(a.words)
           << "\ntranslated " << words_hex(b.words) << "\n";
  const bool same_t = core::bits(a.words[0]) == core::bits(b.words[0]);
  if (unguarded()) RC_ASSERT(same_t);
  bool same_abc = ta.evaluated == tb.evaluated;
  for (std::size_t x = 0; same_abc && x < static_cast<std::size_t>(ta.evaluated); ++x) {
    const auto &p = ta.quads[x], &q = tb.quads[x];
    same_abc = core::bits(p.A) == core::bits(q.A) && core::bits(p.B) == core::bits(q.B) &&
               core::bits(p.C) == core::bits(q.C);
  }
  RC_PRE(same_abc);
  RC_ASSERT(same_t);
  RC_ASSERT(ta.index == tb.index);
}

// ---- Scaling the direction by a power of two -----------------------------------

namespace {
bool scale_direction_exactly(qv::Vector& v, double s) {
  for (auto& x : v.ray.direction) {
    const double p = static_cast<double>(x) * s;
    const float r = static_cast<float>(p);
    if (static_cast<double>(r) != p || (r != 0 && std::fabs(r) < 0x1p-126F) || !std::isfinite(r)) return false;
    x = r;
  }
  return true;
}
bool same_root_signs(const qo::Analysis& a, const qo::Analysis& b) {
  if (a.quads.size() != b.quads.size()) return false;
  for (std::size_t q = 0; q < a.quads.size(); ++q) {
    const auto &x = a.quads[q], &y = b.quads[q];
    if (x.smaller_vs_eps != y.smaller_vs_eps || x.larger_vs_eps != y.larger_vs_eps || x.linear_vs_eps != y.linear_vs_eps)
      return false;
  }
  return true;
}
}  // namespace

// t scales as 1/s exactly, point/normal/index unchanged - for every quadric
// whose roots stay on the same side of eps (roots in the window between eps
// and s*eps change sides: the epsilon is part of the truth).
QC_PROP_PRE(GeometricTruth, DirectionScalingScalesTByInverse, 3000, 1, ()) {
  const qv::Vector v = *gen_finite_vector();
  const int k = *rc::gen::inRange(-20, 21);
  const double s = std::ldexp(1.0, k);
  qv::Vector w = v;
  RC_PRE(scale_direction_exactly(w, s));
  const qo::Analysis a = qo::analyze(v), b = qo::analyze(w);
  log_ref("original", a.geometric);
  log_ref("scaled", b.geometric);
  RC_PRE(a.domain == qo::Domain::kOk);
  RC_PRE(same_root_signs(a, b));  // no root crossed eps (rare: see the test's output)
  const auto &x = a.geometric, &y = b.geometric;
  RC_ASSERT(x.index == y.index);
  if (x.index < 0) return;
  const float t_scaled = static_cast<float>(static_cast<double>(x.words[0]) / s);
  if (normal_or_zero(t_scaled) && normal_or_zero(x.words[0])) RC_ASSERT(core::bits(t_scaled) == core::bits(y.words[0]));
  RC_ASSERT(same_words(x.words, y.words, 1, 8));
}

// The kernel: t_final scales by 1/s and point, normal, index are unchanged
// when no intermediate leaves the normal range and no decision against the
// absolute thresholds changes (branches equal; each candidate on the same side
// of the cap 1000000.125). Both thresholds are not scale-free, so direction
// scaling breaks the kernel exactly there (regressions_test.cpp).
QC_PROP_PRE(KernelModel, DirectionScalingAwayFromThresholds, 3000, 1, ()) {
  const qv::Vector v = *gen_finite_vector();
  const int k = *rc::gen::inRange(-30, 31);
  const double s = std::ldexp(1.0, k);
  qv::Vector w = v;
  RC_PRE(scale_direction_exactly(w, s));
  core::Trace ta, tb;
  const core::Output a = run(v, &ta), b = run(w, &tb);
  RC_LOG() << "s=2^" << k << "\noriginal " << words_hex(a.words) << "\nscaled   " << words_hex(b.words) << "\n";
  bool guard = both_in_normal_range(ta, a, tb, b) && inputs_moderate(v) && inputs_moderate(w);
  for (std::int32_t x = 0; x < ta.evaluated && guard; ++x) {
    const auto &p = ta.quads[static_cast<std::size_t>(x)], &q = tb.quads[static_cast<std::size_t>(x)];
    if (p.branch != q.branch) guard = false;
    if ((p.t_final < core::kInitialTFinal) != (q.t_final < core::kInitialTFinal)) guard = false;
  }
  RC_PRE(guard || unguarded());
  RC_ASSERT(ta.index == tb.index);
  if (ta.index < 0) return;
  RC_ASSERT(core::bits(static_cast<float>(static_cast<double>(a.words[0]) / s)) == core::bits(b.words[0]));
  RC_ASSERT(same_words(a.words, b.words, 1, 8));
}
