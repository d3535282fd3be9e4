// fuzz/fuzz_oracle_judge.cpp - the oracle's judgement and the rigorous bounds
// on adversarial vectors.
//
// Feeds: a byte choosing the core profile (the five presets and variants of
// their options, vectors/from_bytes.hpp pick_profile), then one vector from the
// shared builder (raw bit patterns or structured degenerate cases), at most
// 4 quadrics so that the exact checks stay fast. QUADCHECK_FUZZ_MAX_QUADS=N
// (1..50) in the environment allows up to N, the kernel's 50 at most (the
// throughput on 50-quadric inputs, docs/fuzzing.md). The count byte is read
// modulo N + 1, so the same bytes are other vectors under another N: the
// checked-in seeds and regression inputs are meant for the default 4.
//
// Asserts (abort on failure), with the core model's own words as the result:
//  * oracle::judge (given our model run: its words, through the result
//    record, must be the model's, backend_matches_model) never gives
//    UNEXPLAINED (class, rounding or geometry), and reports no bound bug;
//  * oracle::bound(v, trace, profile) does not throw (its replay reproduces
//    the trace) and is defined exactly when the vector is in the domain;
//  * oracle::check_certified: every bound holds (all_within(), decided
//    exactly); inputs of at most kExactCheckQuads quadrics (all of them at
//    the default 4) also by the exact oracle::check, and the two agree;
//    one larger input in four likewise on one quadric (the input's hash
//    picks both);
//  * every kFlip* rounding class occurs only where bound() flagged that
//    decision at risk, on the flipped quadric (kFlipNearest: nearest or cap
//    at risk; kFlipCap: cap at risk) - the mapping of
//    tests/bounds/soundness_test.cpp.
//
// Search (fuzz_mutator.hpp): a structure-aware LLVMFuzzerCustomMutator and
// LLVMFuzzerCustomCrossOver (QUADCHECK_FUZZ_NO_MUTATOR=1 in the environment
// turns them into libFuzzer's byte mutation, for comparison), and extra
// counters for the size of the errors (bits per field, error/bound ratio,
// ulp distance of each decision to its threshold). With
// QUADCHECK_FUZZ_REPORT=1 each input prints "quadcheck-fuzz: class <name>"
// (the nightly job records when each class was first reached); with
// QUADCHECK_FUZZ_COUNTERS=1 the oracle's counters are printed at exit.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "fuzz_check.hpp"
#include "quadcheck/vectors/from_bytes.hpp"
#include "fuzz_mutator.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace {

namespace qf = quadcheck::fuzz;
namespace qb = quadcheck::vectors::bytes;
namespace core = quadcheck::core;
namespace oracle = quadcheck::oracle;
using oracle::Class;

constexpr const char* kTarget = "fuzz_oracle_judge";
constexpr std::size_t kDefaultMaxQuads = 4;

std::size_t max_quads() {
  static const std::size_t n = [] {
    const char* e = std::getenv("QUADCHECK_FUZZ_MAX_QUADS");
    if (!e || !*e) return kDefaultMaxQuads;
    unsigned long v = 0;
    const char* end = e + std::strlen(e);
    const auto r = std::from_chars(e, end, v);
    if (r.ec != std::errc{} || r.ptr != end || v < 1 || v > core::layout::kMaxQuads) {
      std::fprintf(stderr, "%s: QUADCHECK_FUZZ_MAX_QUADS must be an integer from 1 to %zu, got \"%s\"\n", kTarget,
                   core::layout::kMaxQuads, e);
      std::_Exit(2);  // not exit(): libFuzzer would turn an exit into a crash report, status 77
    }
    return static_cast<std::size_t>(v);
  }();
  return n;
}

#ifdef QUADCHECK_LIBFUZZER
// Extra feedback: the class, the rounding and geometry components, and the
// set of decisions at risk. A new combination is kept in the corpus.
__attribute__((section("__libfuzzer_extra_counters"))) std::uint8_t g_extra[256];
void note(std::size_t k) { g_extra[k % sizeof g_extra] = 1; }
// Error magnitude (fuzz_mutator.hpp): per (region, field) a bucket.
__attribute__((section("__libfuzzer_extra_counters"))) std::uint8_t g_error[2048];
void note_error(std::size_t region, std::size_t bucket) { g_error[(region * 34 + bucket) % sizeof g_error] = 1; }
#else
void note(std::size_t) {}
void note_error(std::size_t, std::size_t) {}
#endif

// Regions of g_error: 0..9 bits of error (A..t1 of any quadric, t, point,
// normal), 10..19 the ratio buckets of the same fields, 20..24 the ulp
// distance of A, disc, t1, t0, the candidate to their thresholds.
// Not inlined: fuzz/coverage.ignorelist leaves it (by name) without coverage
// instrumentation, its feedback being these counters.
__attribute__((noinline)) void error_features(const oracle::BoundsCheck& c, const core::Trace& tr) {
  auto field = [](std::size_t f, float kf, const oracle::FieldCheck& fc) {
    if (!fc.defined) return;
    note_error(f, qf::bit_bucket(qf::error_ulps(kf, fc.observed)));
    note_error(10 + f, qf::ratio_bucket(fc.bound > 0 ? fc.observed / fc.bound : 0));
  };
  for (std::size_t x = 0; x < c.quads.size(); ++x) {
    const core::QuadTrace& t = tr.quads[x];
    const float kf[oracle::kQuadFields] = {t.A, t.B, t.C, t.disc, t.ds, t.t0, t.t1};
    for (std::size_t f = 0; f < oracle::kQuadFields; ++f) field(f, kf[f], c.quads[x][f]);
    note_error(20, qf::bit_bucket(static_cast<double>(core::ulp_distance(t.A, 0.0F))));
    if (t.branch != core::Branch::kAZero) note_error(21, qf::bit_bucket(static_cast<double>(core::ulp_distance(t.disc, 0.0F))));
    if (c.quads[x][6].defined) note_error(22, qf::bit_bucket(static_cast<double>(core::ulp_distance(t.t1, core::kEpsilonAsFloat))));
    if (c.quads[x][5].defined) note_error(23, qf::bit_bucket(static_cast<double>(core::ulp_distance(t.t0, core::kEpsilonAsFloat))));
    if (c.quads[x][5].defined) note_error(24, qf::bit_bucket(static_cast<double>(core::ulp_distance(t.t_final, core::kInitialTFinal))));
  }
  if (!c.same_hit) return;
  field(7, tr.t_final, c.t);
  for (std::size_t k = 0; k < 3; ++k) field(8, tr.point[k], c.point[k]), field(9, 1.0F, c.normal[k]);
}

// QUADCHECK_FUZZ_COUNTERS=1: at exit, on stderr, the oracle's counters over
// every input run (oracle::counters(): what the filter, the second tier and
// GMP decided), to see where the judge's time goes on a corpus (the replay
// driver or libFuzzer's -runs; docs/fuzzing.md, "Throughput per CPU second").
void print_counters() {
  const oracle::Counters c = oracle::counters();
  std::fprintf(stderr,
               "quadcheck-fuzz: counters quads fast %llu exact %llu tight %llu | compares fast %llu exact %llu | "
               "outputs fast %llu exact %llu tight %llu | hits fast %llu exact %llu tight %llu | fields fast %llu "
               "exact %llu\n",
               static_cast<unsigned long long>(c.quads_fast), static_cast<unsigned long long>(c.quads_exact),
               static_cast<unsigned long long>(c.quads_tight), static_cast<unsigned long long>(c.compares_fast),
               static_cast<unsigned long long>(c.compares_exact), static_cast<unsigned long long>(c.outputs_fast),
               static_cast<unsigned long long>(c.outputs_exact), static_cast<unsigned long long>(c.outputs_tight),
               static_cast<unsigned long long>(c.hits_fast), static_cast<unsigned long long>(c.hits_exact),
               static_cast<unsigned long long>(c.hits_tight), static_cast<unsigned long long>(c.fields_fast),
               static_cast<unsigned long long>(c.fields_exact));
}
[[maybe_unused]] const bool g_counters_at_exit = [] {
  const char* e = std::getenv("QUADCHECK_FUZZ_COUNTERS");
  if (e && *e && *e != '0') std::atexit(print_counters);
  return true;
}();

bool report_classes() {
  static const bool on = [] {
    const char* e = std::getenv("QUADCHECK_FUZZ_REPORT");
    return e && *e && *e != '0';
  }();
  return on;
}


std::string context(const quadcheck::vectors::Vector& v, const core::Profile& p) {
  return "\n  profile " + core::profile_name(p) + "\n  vector " + qb::describe(v);
}

std::string field_failures(const oracle::BoundsCheck& c) {
  std::string s;
  char line[160];
  for (std::size_t x = 0; x < c.quads.size(); ++x)
    for (std::size_t f = 0; f < oracle::kQuadFields; ++f) {
      const auto& fc = c.quads[x][f];
      if (fc.defined && !fc.within) {
        std::snprintf(line, sizeof line, "\n  quad %zu %s: bound %.17g < observed %.17g", x,
                      oracle::field_name(static_cast<oracle::Field>(f)), fc.bound, fc.observed);
        s += line;
      }
    }
  auto hit = [&](const char* name, const oracle::FieldCheck& fc) {
    if (fc.defined && !fc.within) {
      std::snprintf(line, sizeof line, "\n  %s: bound %.17g < observed %.17g", name, fc.bound, fc.observed);
      s += line;
    }
  };
  hit("t", c.t);
  for (std::size_t k = 0; k < 3; ++k) hit("point", c.point[k]), hit("normal", c.normal[k]);
  return s;
}

// Inputs of at most this many quadrics (every input at the default of 4)
// are checked by both oracle::check_certified and the exact oracle::check,
// which must agree: a differential test of the certified path. Of the larger
// inputs, one in kExactOneEvery (picked by a hash of the input) also has
// one quadric, picked by the same hash, checked exactly (exact_one_differs):
// check_certified's first tier uses the very stage 1 (SIMD lanes) that
// bound() used, so only an exact check is independent of it. A fault there
// is systematic (a lane position, a branch of stage 1), so a sample finds
// it: over a night every lane position is picked thousands of times, and
// the exact check of every larger input had cost about 5% of the execution
// (docs/fuzzing.md, "Throughput per CPU second").
constexpr std::size_t kExactCheckQuads = 4;
constexpr std::uint64_t kExactOneEvery = 4;

// A hash of the input, eight bytes a step (FNV-1a's constants, then
// SplitMix64's finaliser, so the low bits the picks use depend on every byte).
std::uint64_t input_hash(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ULL ^ size;
  std::size_t k = 0;
  for (; k + 8 <= size; k += 8) {
    std::uint64_t w;
    std::memcpy(&w, data + k, 8);
    h = (h ^ w) * 0x100000001b3ULL;
  }
  for (; k < size; ++k) h = (h ^ data[k]) * 0x100000001b3ULL;
  return qf::mix64(h);
}

// The exact check() of quadric x alone (check() on the vector of that one
// quadric, with its trace fields and bounds: the per-quadric checks use
// nothing else) against check_certified's fields of x; empty when they agree.
std::string exact_one_differs(const quadcheck::vectors::Vector& v, const core::Trace& tr, const core::Profile& p,
                              const oracle::VectorBounds& b, const oracle::BoundsCheck& c, std::size_t x) {
  quadcheck::vectors::Vector one;
  one.id = v.id;
  one.ray = v.ray;
  one.out_init = v.out_init;
  one.quads = {v.quads[x]};
  one.num_quads = 1;
  core::Trace t1{};
  t1.quads[0] = tr.quads[x];
  t1.evaluated = 1;
  t1.index = -1;
  oracle::VectorBounds b1;
  b1.defined = true;
  b1.quads = {b.quads[x]};
  const oracle::BoundsCheck e = oracle::check(one, t1, p, b1);
  if (!e.defined || e.quads.size() != 1) return "the one-quadric check is undefined";
  for (std::size_t k = 0; k < oracle::kQuadFields; ++k) {
    const std::string d = oracle::certified_mismatch(c.quads[x][k], e.quads[0][k]);
    if (!d.empty()) return std::string(oracle::field_name(static_cast<oracle::Field>(k))) + ": " + d;
  }
  return {};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  qb::Bytes in(data, size);
  const core::Profile prof = qb::pick_profile(in);
  const quadcheck::vectors::Vector v = qb::build_vector(in, max_quads());

  core::Trace tr;
  const core::Output out = core::evaluate(v.input(), prof, &tr);
  const quadcheck::vectors::Result res = quadcheck::vectors::core_result(v.id, out, core::profile_name(prof));
  oracle::Options opt;
  opt.profile = prof;

  oracle::Judgement j;
  oracle::VectorBounds own;
  const oracle::VectorBounds* bp = &j.bounds;
  try {
    j = oracle::judge(v, res, opt, out, tr);
    // The judge's own bound is bound(v, tr, prof) (the result is the model's,
    // backend_matches_model is asserted below); outside the domain it has
    // none, and bound() is asked directly.
    if (!j.bound_applies) own = oracle::bound(v, tr, prof), bp = &own;
  } catch (const std::exception& e) {
    qf::fail(kTarget, std::string("exception: ") + e.what() + context(v, prof));
  }

  if (j.cls == Class::kUnexplained || j.rounding == Class::kUnexplained || j.geometry == Class::kUnexplained)
    qf::fail(kTarget, std::string("UNEXPLAINED: class ") + oracle::class_name(j.cls) + ", rounding " +
                          oracle::class_name(j.rounding) + ", geometry " + oracle::class_name(j.geometry) +
                          "; " + j.explanation + context(v, prof));
  if (!j.backend_matches_model)
    qf::fail(kTarget, "the result record's words differ from core::evaluate's" + context(v, prof));
  if (j.bound_bug) qf::fail(kTarget, j.bound_bug_reason + context(v, prof));
  const oracle::VectorBounds& b = *bp;

  const bool in_domain = j.domain == oracle::Domain::kOk;
  if (b.defined != in_domain)
    qf::fail(kTarget, std::string("bound defined = ") + (b.defined ? "true" : "false") + " but domain is " +
                          oracle::domain_name(j.domain) + context(v, prof));
  note(static_cast<std::size_t>(j.cls));
  note(32 + static_cast<std::size_t>(j.rounding));
  note(64 + static_cast<std::size_t>(j.geometry));
  if (report_classes()) std::fprintf(stderr, "quadcheck-fuzz: class %s\n", oracle::class_name(j.cls));
  if (!b.defined) return 0;

  oracle::BoundsCheck c;
  try {
    c = oracle::check_certified(v, tr, prof, b, j.exact_kernel, j.bound_applies ? &j.hit_errors : nullptr);
    if (v.num_quads <= static_cast<std::int32_t>(kExactCheckQuads)) {
      const std::string diff = oracle::certified_mismatch(c, oracle::check(v, tr, prof, b));
      if (!diff.empty()) qf::fail(kTarget, "check_certified differs from check: " + diff + context(v, prof));
    } else if (const std::uint64_t h = input_hash(data, size); h % kExactOneEvery == 0) {
      const std::size_t x = static_cast<std::size_t>(h / kExactOneEvery % static_cast<std::uint64_t>(v.num_quads));
      const std::string diff = exact_one_differs(v, tr, prof, b, c, x);
      if (!diff.empty())
        qf::fail(kTarget, "check_certified differs from check at quadric " + std::to_string(x) + ": " + diff +
                              context(v, prof));
    }
  } catch (const std::exception& e) {
    qf::fail(kTarget, std::string("oracle::check threw: ") + e.what() + context(v, prof));
  }
  error_features(c, tr);
  if (!c.all_within()) qf::fail(kTarget, "BOUND VIOLATED" + field_failures(c) + context(v, prof));
  if (oracle::is_flip(j.rounding) && !oracle::flip_flagged(j, b))
    qf::fail(kTarget, std::string("FLIP NOT FLAGGED: ") + oracle::class_name(j.rounding) + " at quadric " +
                          std::to_string(j.flip_quad) + " -- " + b.describe() + context(v, prof));

  std::size_t risk = 0;
  for (const auto& r : b.at_risk) risk |= std::size_t{1} << static_cast<unsigned>(r.decision);
  note(96 + risk);
  return 0;
}

#ifdef QUADCHECK_LIBFUZZER
namespace {
void read_prefix(qb::Bytes& in) { (void)qb::pick_profile(in); }
}  // namespace
QUADCHECK_FUZZ_CUSTOM_MUTATOR(max_quads(), read_prefix)
#endif
