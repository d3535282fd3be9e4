// quadcheck oracle: exhaustive check of the kernel's calcInvSqRoot
// (core::inv_sqrt) on every binary32 input, against 1/sqrt(x).
//
// What is evaluated. The model core::inv_sqrt_traced<A>(n, read, beyond) is
// run, input by input, in four *variants*: sub = ieee | ftz, crossed with the
// top bit of the shifted word, top = 0 (read=lp64, even beyond) | 1 (read=lp64,
// odd beyond), all with nan=x86. The six *profiles* reported are
//   read=int32      x sub   : the variant whose top bit is the input's sign bit,
//   read=lp64 even  x sub   : the top=0 variant,
//   read=lp64 odd   x sub   : the top=1 variant.
// The int32 row is assembled from the two variants input class by input class
// (input classes never mix signs). That is exact, not a sampling: the model's
// result depends on the read only through invsqrt_estimate_bits, and for every
// F, estimate_bits(F, int32) == estimate_bits(F, lp64, beyond = F >> 31); the
// sweep checks that identity on each input it visits (SweepResult::
// int32_identity_mismatches) and a unit test checks the full results on samples.
//
// NaN modes. nan=canonical differs from nan=x86 only in NaN encodings: in
// core::Arith the mode is consulted only when an operation's result is a NaN,
// and whether a result is a NaN does not depend on the encoding of a NaN operand
// (every operation with a NaN operand gives a NaN), so the two modes have the
// same non-NaN results and NaN at the same places. Where the x86 result is a
// NaN the sweep evaluates the canonical mode too and records both encodings.
//
// Relative error. For a positive finite input x and a non-NaN result y the
// error is e = y*sqrt(x) - 1, computed in double (the bound is proved in
// invsqrt_check.cpp: |computed - e| <= 2^-51 (1 + |e|) + 2^-53). Every extreme
// reported is rechecked exactly: (1 + e)^2 = y^2 x is a 72-bit product, so the
// oracle compares candidates by y*sqrt(y^2 x) in 160-bit binary floating point,
// after collecting in the sweep every input whose double error lies within
// 2^-47 (1 + |best|) of the best.
//
// Scale invariance. For positive normal inputs x and x * 4^k, the model's
// operations all scale by powers of two, so the results should be exact
// scalings: bits(y(x * 4^k)) == bits(y(x)) - k * 2^23. The sweep checks that
// against the reference binades with biased exponents 126 (even) and 127 (odd)
// and reports, per binade, how many inputs break it.
//
// Plain types only: no Boost here (the multiprecision recheck lives in the .cpp).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "quadcheck/core/profile.hpp"

namespace quadcheck::oracle::invsqrt {

// ---------------------------------------------------------------- classes --

enum class InClass : std::uint8_t {
  kPosZero, kNegZero, kPosSub, kNegSub, kPosNormal, kNegNormal,
  kPosInf, kNegInf, kPosQNan, kPosSNan, kNegQNan, kNegSNan,
};
inline constexpr int kInClasses = 12;

enum class OutClass : std::uint8_t {
  kPosZero, kNegZero, kPosSub, kNegSub, kPosNormal, kNegNormal, kPosInf, kNegInf, kNan,
};
inline constexpr int kOutClasses = 9;

// How a NaN result's encoding relates to the computation.
enum class NanRel : std::uint8_t {
  kQuietInput,     // the input NaN with its quiet bit set (sign and payload kept)
  kQuietEstimate,  // the bit-trick estimate y0, a NaN encoding, quieted
  kX86Default,     // 0xFFC00000, the x86 "real indefinite"
  kCanonical,      // 0x7FC00000, the Xilinx FP Operator NaN
  kOther,
};
inline constexpr int kNanRels = 5;

std::string_view in_class_name(InClass c);    // "+0", "-0", "+subnormal", ... "-snan"
std::string_view out_class_name(OutClass c);  // "+0", ..., "-inf", "nan"
std::string_view nan_rel_name(NanRel r);      // "quiet(input)", "quiet(estimate)", ...

constexpr InClass classify_input(std::uint32_t u) {
  const bool neg = (u >> 31) != 0;
  const std::uint32_t e = (u >> 23) & 0xFFu, m = u & 0x7FFFFFu;
  int c;
  if (e == 0) c = m == 0 ? 0 : 2;
  else if (e != 255) c = 4;
  else if (m == 0) c = 6;
  else return (m & 0x400000u) ? (neg ? InClass::kNegQNan : InClass::kPosQNan)
                              : (neg ? InClass::kNegSNan : InClass::kPosSNan);
  return static_cast<InClass>(c + (neg ? 1 : 0));
}

constexpr OutClass classify_output(std::uint32_t u) {
  const int neg = (u >> 31) != 0 ? 1 : 0;
  const std::uint32_t e = (u >> 23) & 0xFFu, m = u & 0x7FFFFFu;
  if (e == 255) return m != 0 ? OutClass::kNan : static_cast<OutClass>(6 + neg);
  if (e == 0) return static_cast<OutClass>((m == 0 ? 0 : 2) + neg);
  return static_cast<OutClass>(4 + neg);
}

// ---------------------------------------------------------------- results --

// The reads reported. kLp64Even / kLp64Odd: read=lp64 with beyond 0 / 1 (only
// bit 0 of beyond matters, see core/invsqrt.hpp).
enum class Read : std::uint8_t { kInt32, kLp64Even, kLp64Odd };
inline constexpr int kReads = 3;

struct ProfileId {
  Read read;
  core::Subnormals sub;
};
// "read=int32,sub=ieee", "read=lp64,beyond=even,sub=ftz", ...
std::string profile_label(ProfileId p);
// A profile of core (nan=x86 unless told) that reproduces it, beyond = 0 or 1.
core::Profile to_core_profile(ProfileId p, core::NanMode nan = core::NanMode::kX86);

inline constexpr std::uint32_t kNoInput = 0xFFFFFFFFu;  // sentinel in "first" fields
// (0xFFFFFFFF is itself an input, a NaN; `count` says whether a field is set.)

// One (input class, output class) cell of a profile.
struct Cell {
  std::uint64_t count = 0;
  std::uint32_t first_input = kNoInput;  // smallest input encoding in the cell
  std::uint32_t last_input = 0;          // largest
  // Smallest / largest output by value (non-NaN cells), ties to the smallest
  // input encoding; for the NaN cell: smallest / largest output encoding.
  std::uint32_t min_output = 0, min_output_input = kNoInput;
  std::uint32_t max_output = 0, max_output_input = kNoInput;
};

// One NaN-encoding relation within an input class, under one NaN mode.
struct NanCell {
  std::uint64_t count = 0;
  std::uint32_t example_input = kNoInput;  // smallest input
  std::uint32_t example_output = 0;
};

// An extreme of the relative error, rechecked exactly.
struct Extreme {
  bool set = false;
  std::uint32_t input = kNoInput;  // smallest input encoding attaining it
  std::uint32_t output = 0;
  double rel_err = 0;              // the exact value rounded to double
  double rel_err_double = 0;       // as the sweep computed it
  std::string rel_err_exact;       // 30 significant digits, from the 160-bit recheck
  std::uint64_t attained_by = 0;   // inputs with exactly this error
  std::uint64_t candidates = 0;    // inputs rechecked in 160 bits: those within the
                                   // tolerance of the best (whatever the thread count)
};

struct ErrStats {
  std::uint64_t count = 0;  // inputs with a non-NaN result
  Extreme min, max;
};

// Per binade (biased exponent 1..254) of positive normal inputs.
struct Binade {
  std::uint64_t inputs = 0;
  std::uint64_t scale_mismatches = 0;          // results not the exact scaling of the reference
  std::uint32_t first_mismatch = kNoInput;
  double min_rel_err = 0, max_rel_err = 0;     // double, over non-NaN results
  std::uint32_t min_input = kNoInput, max_input = kNoInput;
};

struct ProfileResult {
  ProfileId id{};
  std::array<std::array<Cell, kOutClasses>, kInClasses> cells{};
  std::array<std::uint64_t, kInClasses> inputs{};  // per input class
  // Relative error, per input class; meaningful for +subnormal and +normal
  // (the only classes with a finite positive true value).
  ErrStats pos_normal, pos_subnormal;
  std::array<Binade, 256> binades{};  // index = biased exponent of the input
  // [mode: 0 = x86, 1 = canonical][input class][relation]
  std::array<std::array<std::array<NanCell, kNanRels>, kInClasses>, 2> nan{};
};

// lp64-odd against lp64-even, one subnormal mode.
struct NegationCheck {
  std::uint64_t negated = 0;      // bits(odd) == bits(even) ^ 0x80000000, non-NaN
  std::uint64_t both_nan = 0;     // both NaN
  std::uint64_t same_nan = 0;     // ... with the same encoding
  std::uint64_t other = 0;        // anything else
  std::uint32_t first_other = kNoInput;
};

struct SweepOptions {
  std::uint64_t begin = 0;               // input encodings [begin, end)
  std::uint64_t end = 0x1'0000'0000ull;
  unsigned threads = 0;                  // 0: std::thread::hardware_concurrency()
  // false (default): the odd (top = 1) variants are the bitwise negation of
  // the even ones wherever the even result is not a NaN -- a theorem about the
  // model (see below) -- and the model is run only where it is a NaN. true:
  // the model is run on every input for all four variants, and `negation`
  // checks the theorem on each (about 1.4 times the time).
  bool evaluate_odd = false;
  // true (default): the row passes run as Highway SIMD kernels, dispatched at
  // run time to the best target the CPU has (or `simd_target`, one of
  // simd_targets()); false: the scalar loops. The results are the same bytes
  // either way (tests/invsqrt, docs/invsqrt.md).
  bool simd = true;
  std::string simd_target;  // "" = the best; else e.g. "AVX3", "AVX2", "SSE4", "EMU128"
  // Called from the calling thread about every 0.25 s with (done, total).
  std::function<void(std::uint64_t, std::uint64_t)> progress;
};

struct SweepResult {
  std::uint64_t begin = 0, end = 0, inputs = 0;
  unsigned threads = 0;
  double seconds = 0;
  // [read][sub]: sub index 0 = ieee, 1 = ftz.
  // No `{}` here: every member of ProfileResult has its own initializer, and
  // clang 14 (with libstdc++ 12, C++20) segfaults in its front end on the
  // value-initialisation of a nested array of a type holding a std::string
  // (Extreme::rel_err_exact): `std::string a[1][1]{};` alone crashes it
  // (docs/builds.md, "The clang 14 crash").
  std::array<std::array<ProfileResult, 2>, kReads> profiles;
  bool odd_evaluated = false;               // SweepOptions::evaluate_odd
  std::array<NegationCheck, 2> negation{};  // per sub; a tautology unless odd_evaluated
  std::string simd;  // the Highway target the row passes ran on, or "scalar"
  std::uint64_t int32_identity_mismatches = 0;
  std::uint32_t first_int32_identity_mismatch = kNoInput;
  // Reference binades of the scale-invariance check.
  static constexpr int kRefEvenExp = 126, kRefOddExp = 127;

  const ProfileResult& at(Read r, core::Subnormals s) const {
    return profiles[static_cast<int>(r)][s == core::Subnormals::kIeee ? 0 : 1];
  }
};

// Throws std::invalid_argument on a range outside [0, 2^32] or an unknown
// simd_target. Selecting a simd_target sets Highway's process-wide target
// choice for the duration of the call: run one such sweep at a time.
SweepResult sweep(const SweepOptions& opt);

// The Highway targets compiled in and supported by this CPU, best first.
std::vector<std::string> simd_targets();

// The relative error of y against 1/sqrt(x) in 160-bit arithmetic, as a
// decimal string with `digits` significant digits, and rounded to double.
// x positive finite, y not NaN.
struct ExactErr {
  double value;
  std::string text;
};
ExactErr exact_rel_err(float x, float y, int digits = 30);

// Evaluates one profile's result (core model) for one input: the reference
// the sweep is built on, for tests and naive loops.
float eval(ProfileId p, core::NanMode nan, float x);

}  // namespace quadcheck::oracle::invsqrt
