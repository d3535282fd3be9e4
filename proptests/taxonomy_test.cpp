// proptests/taxonomy_test.cpp - the unnormalised-normal and overflow/invalid
// classes are assigned exactly when their conditions hold (docs/oracle.md,
// "Taxonomy"). The vectors are integer scenes scaled by 2^k, k in [-100, 80]
// (|n|^2 subnormal or zero, B*B or the gradient overflowing), and random bit
// patterns, under every preset profile.
#include <cmath>

#include "quadcheck/oracle/oracle.hpp"
#include "support.hpp"

namespace quadcheck::proptest {
namespace {

namespace qo = quadcheck::oracle;

rc::Gen<qv::Vector> gen_scaled_vector() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::pair(gen_int_vector(3), rc::gen::inRange(-100, 81)),
                   [](std::pair<qv::Vector, int> p) {
                     for (auto& q : p.first.quads)
                       for (auto& w : q) w = std::ldexp(w, p.second);
                     return p.first;
                   }),
      gen_bits_vector(3));
}

const core::Profile& gen_profile_pick(std::size_t k) { return core::kPresets[k % core::kPresets.size()].profile; }

// | |n| - 1 | of a reference's normal words.
double length_error(const core::Words8& w) {
  const double x = w[4], y = w[5], z = w[6];
  return std::fabs(std::sqrt(x * x + y * y + z * z) - 1.0);
}

// The kernel's value of an overflow class: its quantity in the trace.
bool named_value_nonfinite(qo::Class c, const core::Trace& tr, std::int32_t quad) {
  auto fin = [](float x) { return std::isfinite(x); };
  const core::QuadTrace* q = quad >= 0 ? &tr.quads[static_cast<std::size_t>(quad)] : nullptr;
  switch (c) {
    case qo::Class::kOverflowA: return q && !fin(q->A);
    case qo::Class::kOverflowB: return q && fin(q->A) && !fin(q->B);
    case qo::Class::kOverflowC: return q && fin(q->A) && fin(q->B) && !fin(q->C);
    case qo::Class::kOverflowDisc: return q && fin(q->A) && fin(q->B) && fin(q->C) && !fin(q->disc);
    case qo::Class::kOverflowRoot: return q && fin(q->disc) && (!fin(q->t0) || !fin(q->t1));
    case qo::Class::kOverflowHitPoint: return !fin(tr.point[0]) || !fin(tr.point[1]) || !fin(tr.point[2]);
    case qo::Class::kOverflowGradient:
      return !fin(tr.gradient[0]) || !fin(tr.gradient[1]) || !fin(tr.gradient[2]);
    case qo::Class::kOverflowNorm2: return !fin(tr.norm2);
    default: return false;
  }
}

// Every float the kernel computed is finite.
bool trace_finite(const core::Trace& tr) {
  auto fin = [](float x) { return std::isfinite(x); };
  for (std::int32_t x = 0; x < tr.evaluated; ++x) {
    const core::QuadTrace& q = tr.quads[static_cast<std::size_t>(x)];
    if (!fin(q.A) || !fin(q.B) || !fin(q.C) || !fin(q.disc) || !fin(q.ds) || !fin(q.t0) || !fin(q.t1)) return false;
  }
  if (tr.index < 0) return true;
  for (std::size_t k = 0; k < 3; ++k)
    if (!fin(tr.point[k]) || !fin(tr.gradient[k])) return false;
  return fin(tr.norm2);
}

// One vector, a preset profile, and the judgement of the model's words.
struct Drawn {
  qv::Vector v;
  core::Profile p;
  qo::Judgement j;
};
Drawn draw() {
  Drawn d;
  d.v = *gen_scaled_vector();
  d.p = gen_profile_pick(*rc::gen::inRange<std::size_t>(0, 5));
  qo::Options o;
  o.profile = d.p;
  d.j = qo::judge(d.v, qv::core_result(d.v.id, core::evaluate(d.v.input(), d.p)), o);
  return d;
}

QC_PROP(Taxonomy, UnnormalisedNormalExactlyWhenTheExactNormalIsNotUnit, 10000, ()) {
  const Drawn d = draw();
  const qo::Judgement& j = d.j;
  const qo::Reference& a = j.exact_kernel;
  const qo::Reference& b = j.geometric;
  RC_PRE(j.domain == qo::Domain::kOk);
  // (a) and (b) take the same hit: same quadric, same root (or a double root).
  bool same_hit = a.index == b.index;
  if (same_hit && a.index >= 0) {
    const qo::QuadInfo& q = j.quads[static_cast<std::size_t>(a.index)];
    const bool roots = (a.candidate == qo::Candidate::kSmaller || a.candidate == qo::Candidate::kLarger) &&
                       (b.candidate == qo::Candidate::kSmaller || b.candidate == qo::Candidate::kLarger);
    same_hit = a.candidate == b.candidate || (roots && q.sign_disc == qo::Sign::kZero);
  }
  const bool cond = same_hit && a.index >= 0 && a.normal_defined && !(length_error(a.words) <= qo::kNormalLengthTolerance);
  RC_CLASSIFY(cond, "unnormalised");
  RC_CLASSIFY(a.index >= 0, "(a) hits");
  RC_LOG() << j.explanation << "\n";
  RC_ASSERT((j.geometry == qo::Class::kGeomUnnormalisedNormal) == cond);
  if (cond) RC_ASSERT(j.cls == qo::Class::kGeomUnnormalisedNormal || j.cls == qo::Class::kBackendMismatch);
}

QC_PROP(Taxonomy, OverflowExactlyWhenTheKernelMadeAnInfOrNaN, 10000, ()) {
  const Drawn d = draw();
  const qv::Vector& v = d.v;
  const core::Profile& p = d.p;
  const qo::Judgement& j = d.j;
  RC_PRE(j.domain == qo::Domain::kOk);  // finite inputs
  core::Trace tr;
  core::evaluate(v.input(), p, &tr);
  const bool overflow = qo::is_overflow(j.rounding);
  RC_CLASSIFY(overflow, "overflow");
  RC_CLASSIFY(!trace_finite(tr), "an inf or NaN in the trace");
  RC_LOG() << j.explanation << "\n";
  // Never without an inf or NaN in the kernel's floats, never on identical words.
  if (trace_finite(tr)) RC_ASSERT(!overflow);
  if (j.rounding == qo::Class::kAgreesExactly) RC_ASSERT(!overflow);
  if (overflow) {
    // The named quantity of the named quadric (or of the hit) is the non-finite one.
    RC_ASSERT(named_value_nonfinite(j.rounding, tr, j.flip_quad));
    RC_ASSERT(j.explanation.find(qo::class_name(j.rounding)) != std::string::npos);
  }
  // A rounding class that is not an overflow has a finite path: its flip
  // quadric's A, B, C (the operands of every test) are finite.
  if (qo::is_flip(j.rounding) && j.rounding != qo::Class::kFlipNearest && j.rounding != qo::Class::kFlipCap &&
      j.flip_quad >= 0) {
    const core::QuadTrace& q = tr.quads[static_cast<std::size_t>(j.flip_quad)];
    RC_ASSERT(std::isfinite(q.A));
    if (j.rounding != qo::Class::kFlipAZero) RC_ASSERT(std::isfinite(q.B) && std::isfinite(q.C) && std::isfinite(q.disc));
  }
}

}  // namespace
}  // namespace quadcheck::proptest
