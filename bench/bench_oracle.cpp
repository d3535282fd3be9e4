// Cost of the oracle beside the core, per ray-quadric test.
//
// Vector sets, generated in memory:
//   /0  default: `quadcheck gen` (families()[0], seed 1): scenes, random, bits,
//       specials, edge cases (about 3200 vectors).
//   /1  scene50: `quadcheck gen --family mixed --rays camera --quads-per-vector 50
//       --count 2000`: every quadric kind, 50 per vector (the judge-scale file's kind).
// Benchmarks (each a full pass over the set per iteration):
//   BM_Core           core::evaluate (the scalar model, no trace)
//   BM_ReferenceA     oracle::reference(v, kExactKernel): the certified path for (a)
//   BM_Analyze        oracle::analyze: both references and the per-quadric analysis
//   BM_Judge          oracle::judge of the core's result (analyze + traced model + metrics + sentence)
//   BM_*Exact         the same with Options::force_exact (every decision and word exact)
//   BM_Bound          oracle::bound(v, trace, profile) from the core's trace (precomputed):
//                     the rigorous error bound alone, the default (enclosure) method
//                     (docs/error-analysis.md, "Cost")
//   BM_BoundRunning   the same with BoundMethod::kRunning (running error analysis)
//   BM_BoundTraced    core::evaluate with trace + oracle::bound: what the judge adds per vector
//   BM_Check          oracle::check: every field's bound tested exactly (GMP), from the
//                     precomputed trace, bound and reference (a)
//   BM_CheckCertified oracle::check_certified, the same decisions from enclosures and
//                     expansions where they decide (the fuzz target's; docs/oracle.md)
// Counters: ns/test = time per ray-quadric test (quadrics the kernel loops over);
// x_core = that time over BM_Core's on the same set (measured once, beside);
// exact_quads = share of quadrics the filter could not decide; exact_refs = share of references
// whose words took the MPFR path (outputs_exact); tight_refs = share of references whose words
// came from the binary128 tier (outputs_tight); exact_hits (BM_Judge) = share
// of judged hits whose errors needed the exact check_hit (oracle::check_hit_certified);
// exact_fields (BM_CheckCertified) = share of per-quadric fields left to GMP.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace qc = quadcheck::core;
namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;

namespace {

struct Set {
  std::vector<qv::Vector> vectors;
  std::vector<qv::Result> results;  // the core's, for BM_Judge
  std::vector<qc::Trace> traces;    // the core's traces (intended profile), for BM_Bound
  std::vector<qo::VectorBounds> bounds;  // their bounds and references (a), for BM_Check*
  std::vector<qo::Reference> refs;
  double tests = 0;                 // ray-quadric tests per pass
  double core_ns_per_test = 0;      // BM_Core's figure, measured once
};

double evaluated_quads(const qv::Vector& v) {
  if (v.num_quads < 0 || v.num_quads > static_cast<std::int32_t>(qc::layout::kMaxQuads)) return 0;
  return static_cast<double>(std::min<std::size_t>(static_cast<std::size_t>(v.num_quads), v.quads.size()));
}

double time_core_pass(const Set& s, int passes) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int p = 0; p < passes; ++p)
    for (const auto& v : s.vectors) {
      const qc::Output o = qc::evaluate(v.input());
      benchmark::DoNotOptimize(o);
    }
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / passes;
}

const Set& get_set(std::int64_t which) {
  static Set sets[2];
  static bool made[2] = {false, false};
  Set& s = sets[which];
  if (made[which]) return s;
  made[which] = true;
  qv::GenOptions opt;
  const qv::Family* fam = nullptr;
  if (which == 0) {
    fam = &qv::families()[0];
  } else {
    fam = qv::find_family("mixed");
    if (!fam) throw std::runtime_error("no gen family 'mixed'");
    opt.rays = "camera";
    opt.quads_per_vector = 50;
    opt.count = 2000;
  }
  fam->generate(opt, [&](const qv::Vector& v) { s.vectors.push_back(v); });
  for (const auto& v : s.vectors) {
    s.tests += evaluated_quads(v);
    qc::Trace tr;
    const qc::Output o = qc::evaluate(v.input(), qc::Profile{}, &tr);
    s.traces.push_back(tr);
    s.results.push_back(qv::core_result(v.id, o, "intended"));
    s.bounds.push_back(qo::bound(v, tr, qc::Profile{}));
    s.refs.push_back(qo::reference(v, qo::Which::kExactKernel));
  }
  // BM_Core's time per pass, for the ratio: the best of a few ~0.1 s rounds.
  const int passes = std::max(1, static_cast<int>(2e7 / std::max(1.0, s.tests)));
  double best = 1e300;
  for (int k = 0; k < 5; ++k) best = std::min(best, time_core_pass(s, passes));
  s.core_ns_per_test = best / s.tests;
  return s;
}

enum class Job { kCore, kReferenceA, kAnalyze, kJudge, kBound, kBoundRunning, kBoundTraced, kCheck, kCheckCertified };

void run(benchmark::State& state, Job job, bool force_exact) {
  const Set& s = get_set(state.range(0));
  qo::Options opt;
  opt.force_exact = force_exact;
  qo::reset_counters();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.vectors.size(); ++i) {
      const qv::Vector& v = s.vectors[i];
      switch (job) {
        case Job::kCore: {
          const qc::Output o = qc::evaluate(v.input());
          benchmark::DoNotOptimize(o);
          break;
        }
        case Job::kReferenceA: {
          const qo::Reference r = qo::reference(v, qo::Which::kExactKernel, opt);
          benchmark::DoNotOptimize(r.words);
          break;
        }
        case Job::kAnalyze: {
          const qo::Analysis a = qo::analyze(v, opt);
          benchmark::DoNotOptimize(a.exact_kernel.words);
          break;
        }
        case Job::kJudge: {
          const qo::Judgement j = qo::judge(v, s.results[i], opt);
          benchmark::DoNotOptimize(j.cls);
          break;
        }
        case Job::kBound: {
          const qo::VectorBounds b = qo::bound(v, s.traces[i], opt.profile);
          benchmark::DoNotOptimize(b.t);
          break;
        }
        case Job::kBoundRunning: {
          const qo::VectorBounds b = qo::bound(v, s.traces[i], opt.profile, qo::BoundMethod::kRunning);
          benchmark::DoNotOptimize(b.t);
          break;
        }
        case Job::kCheck: {
          const qo::BoundsCheck c = qo::check(v, s.traces[i], opt.profile, s.bounds[i]);
          benchmark::DoNotOptimize(c.defined);
          break;
        }
        case Job::kCheckCertified: {
          const qo::BoundsCheck c = qo::check_certified(v, s.traces[i], opt.profile, s.bounds[i], s.refs[i]);
          benchmark::DoNotOptimize(c.defined);
          break;
        }
        case Job::kBoundTraced: {
          qc::Trace tr;
          const qc::Output o = qc::evaluate(v.input(), opt.profile, &tr);
          benchmark::DoNotOptimize(o);
          const qo::VectorBounds b = qo::bound(v, tr, opt.profile);
          benchmark::DoNotOptimize(b.t);
          break;
        }
      }
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  const double tests = static_cast<double>(state.iterations()) * s.tests;
  const double per_test = ns / tests;
  state.counters["ns/test"] = per_test;
  state.counters["x_core"] = per_test / s.core_ns_per_test;
  state.counters["vectors"] = static_cast<double>(s.vectors.size());
  const qo::Counters c = qo::counters();
  const double quads = static_cast<double>(c.quads_fast + c.quads_exact);
  state.counters["exact_quads"] = quads > 0 ? static_cast<double>(c.quads_exact) / quads : 0.0;
  const double refs = static_cast<double>(c.outputs_fast + c.outputs_exact);
  if (refs > 0) state.counters["exact_refs"] = static_cast<double>(c.outputs_exact) / refs;
  if (refs > 0) state.counters["tight_refs"] = static_cast<double>(c.outputs_tight) / refs;
  const double hits = static_cast<double>(c.hits_fast + c.hits_exact);
  if (hits > 0) state.counters["exact_hits"] = static_cast<double>(c.hits_exact) / hits;
  const double fields = static_cast<double>(c.fields_fast + c.fields_exact);
  if (fields > 0) state.counters["exact_fields"] = static_cast<double>(c.fields_exact) / fields;
}

void BM_Core(benchmark::State& st) { run(st, Job::kCore, false); }
void BM_ReferenceA(benchmark::State& st) { run(st, Job::kReferenceA, false); }
void BM_Analyze(benchmark::State& st) { run(st, Job::kAnalyze, false); }
void BM_Judge(benchmark::State& st) { run(st, Job::kJudge, false); }
void BM_Bound(benchmark::State& st) { run(st, Job::kBound, false); }
void BM_BoundRunning(benchmark::State& st) { run(st, Job::kBoundRunning, false); }
void BM_BoundTraced(benchmark::State& st) { run(st, Job::kBoundTraced, false); }
void BM_Check(benchmark::State& st) { run(st, Job::kCheck, false); }
void BM_CheckCertified(benchmark::State& st) { run(st, Job::kCheckCertified, false); }
void BM_ReferenceAExact(benchmark::State& st) { run(st, Job::kReferenceA, true); }
void BM_AnalyzeExact(benchmark::State& st) { run(st, Job::kAnalyze, true); }
void BM_JudgeExact(benchmark::State& st) { run(st, Job::kJudge, true); }

BENCHMARK(BM_Core)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceA)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Analyze)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Judge)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bound)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoundRunning)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoundTraced)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Check)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CheckCertified)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceAExact)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_AnalyzeExact)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_JudgeExact)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
