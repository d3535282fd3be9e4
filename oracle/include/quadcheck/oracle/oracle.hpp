// quadcheck oracle: exact references for dma_master_test and the judge that
// explains every difference between a kernel result and them.
//
// Two references per vector (docs/oracle.md):
//  (a) kExactKernel - the kernel's algorithm with every operation exact: the
//      same branches (A == 0, disc < 0, t1 < eps, t0 > eps), the same scan
//      (strict <, initial bound float(1000000.1) = 1000000.125), the fast
//      inverse square root applied to the float nearest the exact |n|^2 with
//      its Newton step done exactly.
//  (b) kGeometric - the nearest point beyond eps where the ray meets a
//      quadric surface (linear case included, no upper bound), with the exact
//      unit gradient there.
// Every decision is taken exactly (a certified double filter first, exact
// big-integer arithmetic when the filter cannot decide); every output word is
// the correctly rounded float of the exact value.
//
// This header exposes plain types only; Boost.Multiprecision, GMP and MPFR
// stay inside oracle/src. Every function is thread-safe; the only shared
// state is a set of atomic counters.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::oracle {

enum class Which : std::uint8_t { kExactKernel, kGeometric };

struct Options {
  // Used for: the epsilon the kernel compares with (profile.eps: the double
  // nearest 0.0008, or float(0.0008)); calcInvSqRoot's read (profile.read,
  // profile.beyond) in reference (a); the model run that judge() compares a
  // backend's words with. Subnormal flushing and NaN encodings never change
  // the references: they are exact values of the float inputs.
  core::Profile profile{};
  // Skip the fast filters: every decision and word by exact arithmetic.
  // For cross-checking the filters; results are identical by construction.
  bool force_exact = false;
  // How judge() bounds the kernel's rounding error (bounds.hpp).
  BoundMethod bound_method = BoundMethod::kEnclosure;
};

// Whether a vector is inside the kernel's defined domain.
enum class Domain : std::uint8_t {
  kOk,
  kCountNegative,   // num_quads < 0
  kCountAbove50,    // num_quads > 50: the listing indexes past its arrays
  kCoeffsMissing,   // fewer quadrics given than num_quads
  kNonFinite,       // a NaN or infinity in the ray or in an evaluated quadric
};
const char* domain_name(Domain d);

// Exact sign of a quantity, or kNa when the kernel's logic never needs it.
enum class Sign : std::int8_t { kNeg = -1, kZero = 0, kPos = 1, kNa = 2 };
const char* sign_name(Sign s);

// Which root a reference takes from one quadric.
enum class Candidate : std::uint8_t {
  kNone,
  kSmaller,  // the smaller root of A t^2 + B t + C (A != 0)
  kLarger,   // the larger root
  kLinear,   // -C/B (A == 0, B != 0)
};
const char* candidate_name(Candidate c);

// The one class of a vector (docs/oracle.md, "Taxonomy").
enum class Class : std::uint8_t {
  // kernel result vs reference (a)
  kAgreesExactly,   // all 8 words bit-identical to (a)
  kRoundingOnly,    // same decisions and index as (a); words differ by rounding
  kFlipAZero,       // a decision flipped by rounding: the A == 0 test
  kFlipDiscSign,    // ... the disc < 0 test
  kFlipEpsT1,       // ... t1 < eps
  kFlipEpsT0,       // ... t0 > eps
  kFlipNearest,     // ... which candidate is nearest (t comparisons of the scan)
  kFlipCap,         // ... a candidate against the initial bound 1000000.125
  // kernel result vs reference (a): an inf or NaN the kernel's floats make
  // from finite inputs, first in (the explanation names the operation):
  kOverflowA,         // A, the quadratic coefficient
  kOverflowB,         // B
  kOverflowC,         // C
  kOverflowDisc,      // disc = B*B - 4*A*C
  kOverflowRoot,      // a root t0 or t1 (the division by 2*A)
  kOverflowHitPoint,  // the hit point o + t*d
  kOverflowGradient,  // the gradient at the hit
  kOverflowNorm2,     // |n|^2 = n_x^2 + n_y^2 + n_z^2
  // reference (a) vs reference (b): the kernel's algorithm differs from geometry
  kGeomLinearSkipped,          // A == 0: the kernel skips a linear hit t = -C/B
  kGeomNegativeAFarRoot,       // A < 0: t0 is the larger root; the far root is taken
  kGeomNegativeAInsideSkipped, // A < 0: smaller root <= eps < larger root; skipped
  kGeomEpsBoundary,            // a root exactly at eps accepted (truth needs t > eps)
  kGeomBeyondCap,              // nearest hit at t >= 1000000.125 dropped by the scan
  kGeomNormalReversed,         // same hit; the 8-byte read flips the normal (lp64, odd word)
  kGeomUnnormalisedNormal,     // same hit; (a)'s normal is not unit: | |n| - 1 | > kNormalLengthTolerance
  // outside the defined domain (no reference defined)
  kDomainCountNegative,
  kDomainCountAbove50,
  kDomainCoeffsMissing,
  kDomainNonFinite,
  // the backend's words are not the core model's under the stated profile
  kBackendMismatch,
  // never produced by a correct oracle: a vector fitting no class. Tests fail on it.
  kUnexplained,
};
const char* class_name(Class c);
inline constexpr std::size_t kClassCount = static_cast<std::size_t>(Class::kUnexplained) + 1;

// One quadric, decided exactly.
struct QuadInfo {
  Sign sign_a = Sign::kNa;
  Sign sign_disc = Sign::kNa;   // when A != 0
  Sign smaller_vs_eps = Sign::kNa;  // sign(root - eps) when A != 0 and disc >= 0
  Sign larger_vs_eps = Sign::kNa;
  Sign sign_b = Sign::kNa;      // when A == 0
  Sign sign_c = Sign::kNa;      // when A == 0 and B == 0
  Sign linear_vs_eps = Sign::kNa;   // sign(-C/B - eps) when A == 0, B != 0
  core::Branch exact_branch = core::Branch::kAZero;  // the kernel's branch, exact arithmetic
  Candidate kernel_candidate = Candidate::kNone;     // what (a) keeps in t_finals
  Candidate truth_candidate = Candidate::kNone;      // what (b) takes from this quadric
  Class geometry = Class::kAgreesExactly;            // kAgreesExactly or a kGeom* kind
  bool ray_in_surface = false;  // A = B = C = 0: every point of the ray is on the surface
  bool exact_path = false;      // the filter could not decide; exact arithmetic did
  // Plain-double explanation: estimates with absolute error bounds (filter
  // values: |A - A_est| <= A_err, ...), or the nearest doubles (err 0.5 ulp)
  // when the quadric went the exact path.
  double A = 0, A_err = 0, B = 0, B_err = 0, C = 0, C_err = 0, disc = 0, disc_err = 0;
  // The kernel's float trace for this quadric (filled by judge()).
  core::Branch kernel_branch = core::Branch::kAZero;
  Class flip = Class::kAgreesExactly;  // kFlip* when kernel_branch != exact_branch
};

// One reference's output for a vector.
struct Reference {
  Which which = Which::kExactKernel;
  bool defined = false;       // false outside the domain (words are then the miss encoding)
  core::Words8 words{};       // t, point, normal, index: each the correctly rounded float;
                              // a miss: out_init with words[0] = -1 (the kernel's encoding)
  std::int32_t index = -1;
  Candidate candidate = Candidate::kNone;
  bool normal_defined = true; // false when the gradient is exactly zero at the hit
                              // (then (b) writes NaN normal words, (a) the kernel's 0s)
  // Doubles near the exact values, for explanations (NaN on a miss): on the
  // exact path the nearest double (within 2^-248 relative before rounding);
  // on the fast path the midpoint of the certified interval that decided the
  // word, so within one float ulp of the word (2^-23 relative for a normal
  // word), no closer. The words are always correctly rounded.
  double t = 0;
  std::array<double, 3> point{};
  std::array<double, 3> normal{};
};

// Both references and the exact per-quadric analysis.
struct Analysis {
  Domain domain = Domain::kOk;
  std::vector<QuadInfo> quads;
  Reference exact_kernel;  // (a)
  Reference geometric;     // (b)
};

Analysis analyze(const vectors::Vector& v, const Options& opt = {});
Reference reference(const vectors::Vector& v, Which which, const Options& opt = {});

// ---- Metrics ---------------------------------------------------------------

// Distance between two float words: core::ulp_distance (core/float_bits.hpp:
// -0 and +0 are the same point, distance 0, zero_signs_differ set; both NaN
// -> 0, one NaN -> kNanUlps).
inline constexpr std::uint64_t kNanUlps = core::kNanUlps;
struct WordMetric {
  std::uint64_t ulps = 0;
  double bits = 0;            // Herbie bits log2(1 + ulps); 32 for kNanUlps
  bool nan_kernel = false, nan_reference = false;
  bool zero_signs_differ = false;
};
WordMetric word_metric(float kernel, float reference);

struct Metrics {
  bool hit_agrees = false;     // both hit or both miss
  bool index_agrees = false;   // word 7 bit-identical
  std::array<WordMetric, core::layout::kOutWords> words{};
  double max_bits = 0;         // over t and the point (words 0-3), when both hit
  double normal_angle = 0;     // radians between the kernel's normal and the exact one; NaN if undefined
  double normal_length_error = 0;  // |n_kernel| - 1; NaN if undefined
};
Metrics metrics(const core::Words8& kernel, const Reference& ref);

// ---- Judgement -------------------------------------------------------------

struct Judgement {
  Class cls = Class::kUnexplained;       // the one class
  Class rounding = Class::kUnexplained;  // kernel vs (a): kAgreesExactly, kRoundingOnly, kFlip*
  Class geometry = Class::kUnexplained;  // (a) vs (b): kAgreesExactly or kGeom*
  Domain domain = Domain::kOk;
  bool backend_matches_model = true;     // result words == core::evaluate(vector, profile)
  std::int32_t flip_quad = -1;           // quadric whose flipped decision explains `rounding`
  std::int32_t geometry_quad = -1;       // quadric whose kind explains `geometry`
  std::int32_t kernel_index = -1;        // the model's success_index
  Reference exact_kernel, geometric;
  Metrics vs_exact, vs_geometric;
  std::vector<QuadInfo> quads;
  std::string explanation;

  // The rigorous error bound (bounds.hpp) beside the measured error
  // (docs/oracle.md, "quadcheck judge"). It is the bound of the core model's
  // run under the profile, so it applies only when the result's words are
  // that model's: in the domain, backend_matches_model, and not the oracle
  // backend (whose words are (a) itself).
  bool bound_applies = false;
  std::string bound_reason;   // why not, when !bound_applies
  VectorBounds bounds;        // when bound_applies: bounds.at_risk = the decisions at risk
  // |kernel - exact (a)| for t, the point and the normal, decided exactly;
  // hit_errors.same_hit is false on a miss or when the kernel's hit is not
  // (a)'s (then there is no error to put beside the bound).
  HitCheck hit_errors;
  // error / bound per field (0 when the error is 0 or the bound infinite;
  // +inf when the bound is 0 and the error is not), and their maximum.
  // NaN when there is no error (see hit_errors).
  double ratio_t = 0;
  std::array<double, 3> ratio_point{}, ratio_normal{};
  double worst_ratio = 0;
  // A bound bug: some error exceeds its bound (a ratio > 1), or the vector's
  // kFlip* decision (`rounding`) was not flagged at risk. Never produced by a
  // correct bound: counted like UNEXPLAINED.
  bool bound_bug = false;
  std::string bound_bug_reason;
};

// The backend is checked against its model: core::evaluate under
// opt.profile, except for results whose backend is kOracleBackend ("oracle",
// written by `eval --backend oracle`), whose model is reference (a) for
// `words` and reference (b) for the optional `geometric` words. A mismatch is
// kBackendMismatch. Judging the oracle's own results therefore gives
// rounding == kAgreesExactly for every in-domain vector (geometry is still
// (a) vs (b)).
inline constexpr const char* kOracleBackend = "oracle";
Judgement judge(const vectors::Vector& v, const vectors::Result& kernel_result,
                const Options& opt = {});
// The same with the model's run given: `model` and `trace` must be
// core::evaluate(v.input(), opt.profile, &trace) (what the one above
// computes first). For callers that have run the model already, for its
// trace: the fuzz targets, which would otherwise run it twice per input.
Judgement judge(const vectors::Vector& v, const vectors::Result& kernel_result, const Options& opt,
                const core::Output& model, const core::Trace& trace);

// A normal the kernel's algorithm normalises has | |n| - 1 | <= this. The fast
// inverse square root's relative error on every positive normal input lies in
// [-1.7523387e-3, +1.634632e-7] under IEEE subnormals (`quadcheck invsqrt`,
// docs/invsqrt.md); the float rounding of |n|^2 and of the three products
// adds below 2^-21; 2^-9 = 1.953e-3 is the next power of two above their sum.
// Beyond it the input |n|^2 was outside that accurate range: zero, subnormal,
// in the lowest binade under flush-to-zero, overflowed or infinite.
inline constexpr double kNormalLengthTolerance = 0x1p-9;

// The overflow/invalid classes (kOverflowA .. kOverflowNorm2).
bool is_overflow(Class c);

// The classes of a decision flipped by rounding (kFlipAZero .. kFlipCap).
bool is_flip(Class c);
// Whether a quadric's bounds flag the decision of a per-quadric flip class
// (a_zero, disc_sign, t1_eps, t0_eps; false for the others).
bool quad_flagged(Class flip, const QuadBounds& q);
// Whether the bound flagged the decision the judgement found flipped: the
// flip quadric's flag, nearest or cap for kFlipNearest, cap for kFlipCap;
// true when j.rounding is not a flip. judge() counts a false as a bound bug.
bool flip_flagged(const Judgement& j, const VectorBounds& b);

// ---- Counters --------------------------------------------------------------

// How often each path ran since the last reset (process-wide, atomic).
struct Counters {
  std::uint64_t quads_fast = 0;       // quadrics decided by the double filter
  std::uint64_t quads_exact = 0;      // quadrics that needed exact arithmetic
  std::uint64_t compares_fast = 0;    // scan comparisons decided by intervals
  std::uint64_t compares_exact = 0;   // ... by exact arithmetic
  std::uint64_t outputs_fast = 0;     // references whose words came from intervals
  std::uint64_t outputs_exact = 0;    // ... from the 256-bit MPFR path
  std::uint64_t midpoints_exact = 0;  // words whose rounding needed an exact midpoint test
  std::uint64_t hits_fast = 0;        // judged hits whose errors intervals decided (check_hit_certified)
  std::uint64_t hits_exact = 0;       // ... that needed the exact check_hit
  // Of the fast counts above: those the double bounds left undecided and the
  // binary128 tier (fast.hpp, tight_coeffs) decided, without exact arithmetic.
  std::uint64_t quads_tight = 0;
  std::uint64_t outputs_tight = 0;
  std::uint64_t hits_tight = 0;
  // check_certified's per-quadric fields (bounds.hpp): decided from
  // enclosures or exact expansions (double or binary128), and those left to
  // GMP; a repeated quadric's copied fields are not counted.
  std::uint64_t fields_fast = 0;
  std::uint64_t fields_exact = 0;
};
Counters counters();
void reset_counters();

// The epsilon the kernel compares with under a profile, as a double.
double epsilon(const core::Profile& p);
// float(1000000.1) = 1000000.125: the scan's initial t_final.
inline constexpr double kCap = static_cast<double>(core::kInitialTFinal);

}  // namespace quadcheck::oracle
