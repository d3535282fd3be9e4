// quadcheck oracle: a rigorous per-vector bound on the kernel's rounding error
// (docs/error-analysis.md).
//
// bound() takes a vector, the core model's trace of it under a profile, and
// the profile, and returns for every quantity the kernel computes (per
// quadric A, B, C, disc, sqrt(disc), t0, t1; for the hit t, the point and the
// normal) an absolute bound on the distance between the kernel's float and
// the exact value of reference (a), the exact-arithmetic kernel
// (docs/oracle.md): |kernel - exact| <= bound. Two methods (BoundMethod):
// the default encloses the exact values in outward-rounded double intervals
// (the certified filter's own enclosures) and bounds the distance from the
// trace's floats to them; the other is a running error analysis (Higham),
// one step per float operation of the listing with its exact local error.
// Either way the bound's own rounding is made safe, so the bound is never
// too small (docs/error-analysis.md). The fast inverse square root: (a)
// applies the bit trick to the float nearest the exact |n|^2, whose estimate
// is confined by monotonicity; its approximation error is common to the
// kernel and (a).
//
// Where a bound straddles one of the kernel's thresholds, the decision is "at
// risk": rounding may have flipped it. A decision reported NOT at risk is
// certainly the exact kernel's (docs/error-analysis.md, "Decisions").
//
// Plain types only: no Boost in this header. Cheap (double arithmetic, no
// allocation beyond the result vectors; the enclosure method costs less than
// the certified reference path, bench/bench_oracle.cpp BM_Bound). Thread-safe,
// no shared state.
//
//   core::Trace tr;
//   core::evaluate(v.input(), profile, &tr);
//   const oracle::VectorBounds b = oracle::bound(v, tr, profile);
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::oracle {

struct Reference;  // oracle.hpp

// The kernel's decisions that rounding can flip (the kFlip* classes).
enum class Decision : std::uint8_t {
  kAZero,     // A == 0                      (Class::kFlipAZero)
  kDiscSign,  // disc < 0                    (kFlipDiscSign)
  kEpsT1,     // t1 < eps                    (kFlipEpsT1)
  kEpsT0,     // t0 > eps                    (kFlipEpsT0)
  kNearest,   // which candidate is nearest  (kFlipNearest)
  kCapBound,  // a candidate vs 1000000.125  (kFlipCap)
};
const char* decision_name(Decision d);

struct AtRisk {
  Decision decision;
  std::int32_t quad;  // the quadric whose test (or candidate) is at risk
};

// One quadric. Each double is an absolute bound on |kernel float - exact
// value of reference (a)|; +inf means "no finite bound" (overflow, NaN, a
// denominator that may be zero). NaN means "not computed by the kernel" (it
// left the quadric before that step): disc after A == 0; ds, t0, t1 after
// disc < 0. The root bounds hold whenever the exact A != 0 and the exact
// disc >= 0 (the exact roots exist); the disc bound always.
struct QuadBounds {
  double A = 0, B = 0, C = 0, disc = 0, ds = 0, t0 = 0, t1 = 0;
  core::Branch branch = core::Branch::kAZero;  // the kernel's (from the trace)
  bool at_risk_a_zero = false;     // the exact A could be on the other side of "== 0"
  bool at_risk_disc_sign = false;  // the exact disc could be on the other side of "< 0"
  bool at_risk_t1_eps = false;     // the exact t1 could be on the other side of eps
  bool at_risk_t0_eps = false;     // the exact t0 could be on the other side of eps
  // The candidate the kernel kept (t0 for near_root, t1 for far_root): its
  // float and bound; NaN bound when the quadric gave no candidate.
  float candidate = 0;
  double candidate_bound = 0;
  bool at_risk_cap = false;        // the candidate's exact value could be on the other side of 1000000.125
};

struct VectorBounds {
  // false outside the kernel's domain (reference (a) undefined) or when the
  // trace's status is not ok; then nothing else is meaningful.
  bool defined = false;
  std::vector<QuadBounds> quads;  // one per evaluated quadric
  std::int32_t index = -1;        // the kernel's success_index (from the trace)
  // For the kernel's hit: bounds on t, the point and the normal (absolute,
  // per component), and on the intermediates (half gradient, |n|^2, the
  // inverse square root's result). They hold when the kernel's hit is
  // (a)'s hit (same index, same root) - i.e. whenever no decision flipped,
  // which is certain when `at_risk` is empty. NaN on a miss.
  double t = 0;
  std::array<double, 3> point{};
  std::array<double, 3> normal{};
  std::array<double, 3> gradient{};
  double norm2 = 0;
  double invsqrt = 0;  // |y_kernel - y_(a)|, y = calcInvSqRoot result (the scale factor)
  bool invsqrt_estimate_certain = false;  // the kernel's bit-trick estimate is (a)'s
  bool at_risk_nearest = false;  // another candidate could be the exact nearest
  bool at_risk_cap = false;      // some candidate could be on the other side of the cap
  std::vector<AtRisk> at_risk;   // every decision at risk, in quadric order

  bool any_at_risk() const { return !at_risk.empty(); }
  bool at_risk_of(Decision d) const;
  std::string describe() const;  // one line: the decisions at risk, or "no decision at risk"
};

// How the per-quadric bounds (A .. t1) are obtained (docs/error-analysis.md,
// "Two methods"). The hit's bounds (point, normal) are a running analysis in both.
enum class BoundMethod : std::uint8_t {
  // The exact values enclosed by the certified double filter (fast.hpp);
  // bound = the farthest point of the enclosure from the trace's float. Needs
  // no replay, so it applies to the trace's floats whatever made them. The
  // default: the cheapest, and within a few 2^-50 of the observed error.
  kEnclosure,
  // Running error analysis, one step per float operation of the listing with
  // its exact local error, propagated in absolute value: what the operations
  // could have accumulated. The replay must reproduce the trace.
  kRunning,
};
const char* method_name(BoundMethod m);
bool parse_method(const std::string& s, BoundMethod* out);

// The bound for one kernel run. `trace` should come from
// core::evaluate(v.input(), profile, &trace) with this profile. kEnclosure
// bounds the trace's own floats and throws std::invalid_argument only when
// its branches are not the ones its floats take under the profile (or the
// hit is not a candidate); kRunning recomputes the kernel's float operations
// under the profile and throws if they do not reproduce the trace.
VectorBounds bound(const vectors::Vector& v, const core::Trace& trace, const core::Profile& profile,
                   BoundMethod method = BoundMethod::kEnclosure);
// Convenience: runs the core model itself.
VectorBounds bound(const vectors::Vector& v, const core::Profile& profile = {},
                   BoundMethod method = BoundMethod::kEnclosure);

// ---- Verification against exact arithmetic (tests, tightness reports) -----

// One field: the bound, the observed error |kernel - exact (a)| (a double
// within 2^-50 relative of the exact distance; +inf if the kernel's float is
// not finite), and whether the bound holds, decided exactly.
struct FieldCheck {
  bool defined = false;  // the exact value exists and the kernel computed the float
  double bound = 0;
  double observed = 0;
  double exact = 0;      // the exact value (nearest double), for relative figures
  bool within = true;
};

// The output fields of the bounds, the error checks and the judgement line:
// the per-quadric ones (kA .. kT1, kQuadFields of them), then the hit's t,
// point and normal. field_name() is their one spelling.
enum class Field : std::uint8_t { kA, kB, kC, kDisc, kDs, kT0, kT1, kT, kPoint, kNormal };
inline constexpr std::size_t kQuadFields = 7;
inline constexpr std::size_t kFieldCount = 10;
const char* field_name(Field f);
// All kFieldCount names in order (the columns of `quadcheck bounds`).
std::vector<std::string> field_names();

struct BoundsCheck {
  bool defined = false;
  std::vector<std::array<FieldCheck, kQuadFields>> quads;
  // The hit's fields: defined when the kernel's hit is (a)'s (same index and root).
  bool same_hit = false;
  FieldCheck t;
  std::array<FieldCheck, 3> point{}, normal{};
  bool all_within() const;
};

// Exact (GMP) comparison of every bound with the exact-arithmetic kernel's
// values. Slow (microseconds per quadric): for tests and reports.
BoundsCheck check(const vectors::Vector& v, const core::Trace& trace, const core::Profile& profile,
                  const VectorBounds& b);

// The hit's fields alone (t, point, normal), exactly as check() does them:
// one exact quadric (the winner), so cheap enough for every judged vector
// (judge() uses it). `ref_a` is reference (a) of v under the profile.
// same_hit false (the kernel misses, or its hit is not (a)'s: other index or
// other root) leaves the fields undefined.
struct HitCheck {
  bool same_hit = false;
  FieldCheck t;
  std::array<FieldCheck, 3> point{}, normal{};
};
HitCheck check_hit(const vectors::Vector& v, const core::Trace& trace, const core::Profile& profile,
                   const VectorBounds& b, const Reference& ref_a);
// The same from the certified filter's enclosures (fast.hpp) where they
// decide (the hit's root and |n|^2's float certain, every "within" decided,
// the error known to 2^-10 relative (the kernel's float outside the
// enclosure) or exactly 0: `observed` is then the middle of its
// enclosure), else check_hit itself; what judge() uses unless force_exact.
// Counters::hits_fast / hits_exact count the two paths.
HitCheck check_hit_certified(const vectors::Vector& v, const core::Trace& trace, const core::Profile& profile,
                             const VectorBounds& b, const Reference& ref_a);

// check() without big numbers where a certified cheap computation decides:
// the same `defined` and `within` for every field (decided exactly), the
// observed error within 2^-10 relative of check()'s (exactly 0 where it is
// 0), `exact` the middle of the enclosure that decided. Each per-quadric
// field comes from stage 1's enclosure (A .. disc in its midpoint-radius
// form, bound()'s own), else exact expansions in double, else (where those
// do not fit their storage) the binary128 tier and binary128 expansions,
// else GMP as in check()
// (Counters::fields_fast / fields_exact); a quadric that repeats an earlier
// one word for word takes its checks; the hit as check_hit_certified.
// `ref_a` is reference (a) of v under the profile (a Judgement's
// exact_kernel); `hit`, when given, is check_hit_certified's answer for the
// same trace and bounds (a Judgement's hit_errors), taken as the hit's
// fields instead of computing it again. For the fuzz targets and the
// nightly job, where check()'s GMP on every field was most of the time
// (docs/fuzzing.md).
BoundsCheck check_certified(const vectors::Vector& v, const core::Trace& trace, const core::Profile& profile,
                            const VectorBounds& b, const Reference& ref_a, const HitCheck* hit = nullptr);
// Where a check_certified (or check_hit_certified) field differs from the
// exact one beyond that promise, in words; empty when it keeps it. The
// second form names the first such field of a whole check.
std::string certified_mismatch(const FieldCheck& certified, const FieldCheck& exact);
std::string certified_mismatch(const BoundsCheck& certified, const BoundsCheck& exact);

}  // namespace quadcheck::oracle
